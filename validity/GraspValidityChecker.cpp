#include "ompl_grasp/validity/GraspValidityChecker.h"

#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/detail/Timing.h"

namespace ompl_grasp
{
    namespace
    {
        int targetIndex(const CollisionScenePtr &scene, const std::string &target)
        {
            if (!scene)
                throwError("GraspValidityChecker: null collision scene");
            const int i = scene->objectIndex(target);
            if (i < 0)
            {
                std::ostringstream known;
                for (std::size_t k = 0; k < scene->objects().size(); ++k)
                    known << (k ? ", " : "") << scene->objects()[k].id;
                throwError("GraspValidityChecker: unknown target object '", target, "' (known: ", known.str(), ")");
            }
            return i;
        }

        /** printf-style rejection reason into \a out, reusing its capacity (no allocation once it is large
            enough: evaluate() is on the goal sampler's hot path); numbers as %g, as an ostream prints them. */
        void setReason(std::string &out, const char *format, ...)
        {
            char buffer[256];
            va_list args;
            va_start(args, format);
            std::vsnprintf(buffer, sizeof buffer, format, args);
            va_end(args);
            out.assign(buffer);
        }
    }  // namespace

    GraspValidityChecker::GraspValidityChecker(CollisionScenePtr scene, const std::string &target,
                                               GraspScorerPtr scorer, const Eigen::Vector3d &center_W,
                                               double torqueScale, GraspValidityOptions options)
      : scene_(std::move(scene))
      , target_(target)
      , hand_(createHandModel(scene_, targetIndex(scene_, target), options.fingerOpening))
      , scorer_(std::move(scorer))
      , center_(center_W)
      , torqueScale_(torqueScale)
      , options_(std::move(options))
      , data_([s = scene_.get()] { return std::make_unique<HandCloseData>(*s); })
    {
        if (!scorer_)
            throwError("GraspValidityChecker: null scorer");
        // options left at their defaults (the BH8-280's) take the hand description's pad friction and finger forces
        const HandDescription &hd = scene_->robot()->hand();
        if (options_.hand.mu == HandCloseOptions().mu)
            options_.hand.mu = hd.mu;
        if (options_.minContacts == GraspValidityOptions().minContacts && hd.minContacts > 0)
            options_.minContacts = hd.minContacts;
        const SqueezeBalanceOptions defaults;
        if (options_.squeeze.fingerForce == defaults.fingerForce && options_.squeeze.forceRatio == defaults.forceRatio)
        {
            options_.squeeze.fingerForce = hd.minFingerForce;
            options_.squeeze.forceRatio = hd.maxFingerForce / hd.minFingerForce;
        }
        if (!center_.allFinite())
            throwError("GraspValidityChecker: object centre must be finite");
        if (!(torqueScale_ > 0.0) || !std::isfinite(torqueScale_))
            throwError("GraspValidityChecker: torqueScale must be finite and > 0, got ", torqueScale_);
        if (options_.minContacts < 1)
            throwError("GraspValidityChecker: minContacts must be >= 1, got ", options_.minContacts);
        if (!std::isfinite(options_.minScore))
            throwError("GraspValidityChecker: minScore must be finite");
        if (!std::isfinite(options_.frictionSafetyFactor) || options_.frictionSafetyFactor < 1.0)
            throwError("GraspValidityChecker: frictionSafetyFactor must be finite and >= 1, got ",
                       options_.frictionSafetyFactor);
        if (options_.squeezeCheckBelowContacts < 0)
            throwError("GraspValidityChecker: squeezeCheckBelowContacts must be >= 0, got ",
                       options_.squeezeCheckBelowContacts);
        if (options_.squeezeCheckBelowContacts > 0)
        {
            // validates every squeeze option (the contacts of a dummy grasp are valid)
            SqueezeBalanceOptions so = options_.squeeze;
            so.center = center_;
            so.frictionSafetyFactor = options_.frictionSafetyFactor;
            try
            {
                squeezeBalance({}, {}, so);
            }
            catch (const Error &e)
            {
                throwError("GraspValidityChecker: squeeze: ", e.what());
            }
        }
    }

    bool GraspValidityChecker::squeezeHolds(const std::vector<Contact> &contacts) const
    {
        if (static_cast<int>(contacts.size()) >= options_.squeezeCheckBelowContacts)
            return true;
        thread_local std::vector<char> active;
        active.resize(contacts.size());
        for (std::size_t i = 0; i < contacts.size(); ++i)
            active[i] = hand_->fingerOfLink(contacts[i].link) >= 0 ? 1 : 0;
        SqueezeBalanceOptions so = options_.squeeze;
        so.center = center_;
        so.frictionSafetyFactor = options_.frictionSafetyFactor;
        return squeezeBalance(contacts, active, so);
    }

    bool GraspValidityChecker::evaluate(const ArmVector &qArm, double spread, GraspEvaluation &out,
                                        bool squeezeTest) const
    {
        out.accepted = false;
        out.score = out.formClosureMargin = out.internalForceMargin = 0.0;
        out.forceClosure = false;
        out.rankG = 0;
        out.spread = spread;
        out.reason.clear();
        out.closeSeconds = out.scoreSeconds = 0.0;
        if (!qArm.allFinite() || !std::isfinite(spread))
        {
            out.reason = "non-finite arm state or spread";
            return false;
        }
        HandCloseData &data = data_.local();
        const auto t0 = std::chrono::steady_clock::now();
        const bool closed = hand_->close(qArm, spread, options_.hand, data, data.result);
        out.closeSeconds = detail::secondsSince(t0);
        out.contacts = data.result.contacts;
        out.qHand = data.result.qHand;
        out.obstacleHit = data.result.obstacleHit;
        if (!closed)
        {
            out.reason = data.result.reason;
            return false;
        }
        if (static_cast<int>(out.contacts.size()) < options_.minContacts)
        {
            setReason(out.reason, "only %zu contacts (need %d)", out.contacts.size(), options_.minContacts);
            return false;
        }
        if (out.obstacleHit && options_.rejectObstacleContact)
        {
            out.reason = "a finger stopped at an obstacle";
            return false;
        }
        const auto t1 = std::chrono::steady_clock::now();
        try
        {
            ForceClosureOptions fo = options_.forceClosure;
            fo.center = center_;
            fo.torqueScale = torqueScale_;
            Eigen::MatrixXd J;
            if (options_.useHandJacobian || options_.requireInternalForceControl)
            {
                J = hand_->contactJacobian(out.contacts, fo.model, data);
                fo.handJacobian = &J;
            }
            else
                fo.handJacobian = nullptr;
            thread_local GraspQualityWorkspace workspace;
            const ForceClosureResult fc = checkForceClosure(out.contacts, fo, workspace);
            out.rankG = fc.rankG;
            out.formClosureMargin = fc.formClosureMargin;
            out.internalForceMargin = fc.internalForceMargin;
            out.forceClosure = fc.frictionalFormClosure &&
                               (!options_.requireInternalForceControl || !fo.handJacobian || fc.forceClosure);
            if (options_.requireForceClosure && !out.forceClosure)
            {
                setReason(out.reason, "no force closure (rank G %d, LP2 d* %g, LP3 d* %g)", fc.rankG,
                          fc.formClosureMargin, fc.internalForceMargin);
                out.scoreSeconds = detail::secondsSince(t1);
                return false;
            }
            if (options_.requireForceClosure && options_.frictionSafetyFactor > 1.0)
            {
                thread_local std::vector<Contact> reduced;
                reduced.assign(out.contacts.begin(), out.contacts.end());
                for (Contact &c : reduced)
                    c.mu /= options_.frictionSafetyFactor;
                ForceClosureOptions fr = fo;
                fr.handJacobian = nullptr;
                const ForceClosureResult fcr = checkForceClosure(reduced, fr, workspace);
                if (!fcr.frictionalFormClosure)
                {
                    setReason(out.reason, "no force closure with mu / %g (LP2 d* %g)", options_.frictionSafetyFactor,
                              fcr.formClosureMargin);
                    out.scoreSeconds = detail::secondsSince(t1);
                    return false;
                }
            }
            // the squeeze test before the score: a pinch that fails it is not scored
            if (squeezeTest && !squeezeHolds(out.contacts))
            {
                out.reason = "the fingers' squeeze cannot hold the object's weight (squeezeBalance)";
                out.scoreSeconds = detail::secondsSince(t1);
                return false;
            }
            GraspContacts gc{out.contacts, center_, torqueScale_, fo.handJacobian};
            out.score = scorer_->score(gc);
        }
        catch (const Error &e)
        {
            out.reason = std::string("grasp analysis failed: ") + e.what();
            out.scoreSeconds = detail::secondsSince(t1);
            return false;
        }
        out.scoreSeconds = detail::secondsSince(t1);
        if (!(out.score > options_.minScore))
        {
            setReason(out.reason, "%s score %g not above %g", scorer_->name().c_str(), out.score, options_.minScore);
            return false;
        }
        out.accepted = true;
        return true;
    }
}  // namespace ompl_grasp
