/* ompl_grasp: GraspGoalRegion: construction, acceptance, one grasp attempt (candidate, slide, IK, close, score, approach
   and lift checks) and findGrasp(). The slide is in GraspGoalSlide.cpp, the OMPL goal interface and the grasp store in
   GraspGoalQueries.cpp. */
#include "ompl_grasp/goals/GraspGoalRegion.h"

#include <array>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <ompl/base/SpaceInformation.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/detail/Timing.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"
#include "ompl_grasp/validity/ArmValidityChecker.h"

namespace ompl_grasp
{
    namespace
    {

        const SceneObject &requireTarget(const CollisionScenePtr &scene, const std::string &target)
        {
            if (!scene)
                throwError("GraspGoalRegion: null collision scene");
            const int i = scene->objectIndex(target);
            if (i < 0)
            {
                std::ostringstream known;
                for (std::size_t k = 0; k < scene->objects().size(); ++k)
                    known << (k ? ", " : "") << scene->objects()[k].id;
                throwError("GraspGoalRegion: unknown target object '", target, "' (scene objects: ", known.str(), ")");
            }
            return scene->objects()[i];
        }

        /* The widths (m, ascending) across which the two-opposing-one rules of \a target's approach parts close the
           hand, whatever the aperture. */
        std::vector<double> pinchWidths(const GraspTarget &target, ApproachOptions probe)
        {
            probe.hand->aperture = probe.hand->circleAperture = 1e3;
            probe.maxAperture = 0.0;
            std::vector<double> widths;
            for (const ApproachPart &part : target.approachParts())
            {
                const ApproachRules rules(part.primitive, probe);
                for (const ApproachCandidate &c : rules.candidates())
                    if (c.spread == 0.0 && c.width > 0.0)
                        widths.push_back(c.width);
            }
            std::sort(widths.begin(), widths.end());
            return widths;
        }

        /* The opened hand of a wide target: its opening (rad) and the hand geometry the approach rules get. */
        struct Opening
        {
            double opening = 0.0;
            HandGeometry hand;
        };

        /* GraspGoalOptions::fingerOpening < 0: no opening when the target's narrowest pinch fits between the travel
           hand's (\a straight) fingers; else the smallest opening (bisection to 0.005 rad) whose
           aperture (the gap between the opened distal links, BarrettHand::openGeometry()) leaves fingerClearance +
           openingMargin beside the widest pinch that the hand's largest opening (HandDescription::maxOpening) fits. */
        Opening automaticOpening(const GraspGoalOptions &o, const HandGeometry &straight, const CollisionScenePtr &scene,
                                 int target, const GraspTarget &gt)
        {
            Opening none{0.0, straight};
            const HandDescription &hd = scene->robot()->hand();
            if (!(hd.maxOpening > 0.0) || hd.family != HandFamily::Barrett)
                return none;
            ApproachOptions probe = o.approach;
            probe.hand = straight;
            const std::vector<double> widths = pinchWidths(gt, probe);
            const double clearance = o.approach.fingerClearance;
            // an object the straight fingers pass at all keeps them (its grasp state stays valid for stock planners)
            if (widths.empty() || widths.front() <= straight.aperture)
                return none;
            auto geometry = [&](double opening) { return createHandModel(scene, target, opening)->openGeometry(); };
            const double widest = geometry(hd.maxOpening).aperture - 2.0 * (clearance + o.openingMargin);
            double width = -1.0;
            for (double w : widths)
                if (w <= widest)
                    width = w;
            if (width < 0.0)
                return none;
            const double wanted = width + 2.0 * (clearance + o.openingMargin);
            double lo = 0.0, hi = hd.maxOpening;
            while (hi - lo > 0.005)
            {
                const double mid = 0.5 * (lo + hi);
                (geometry(mid).aperture >= wanted ? hi : lo) = mid;
            }
            return {hi, geometry(hi)};
        }

        /* \a o with the approach rules' hand measured from the robot (when not given; opened for a wide target) and
           the stand-off resolved. */
        GraspGoalOptions withHandGeometry(GraspGoalOptions o, const CollisionScenePtr &scene, int target,
                                          const GraspTarget &gt)
        {
            // contact counts left at the BH8-280's defaults follow the hand: a parallel jaw holds with 2 pads
            const HandDescription &hd = scene->robot()->hand();
            const GraspGoalOptions defaults;
            if (o.grasp.minContacts == defaults.grasp.minContacts && hd.minContacts > 0)
                o.grasp.minContacts = hd.minContacts;
            if (o.preferredMinContacts == defaults.preferredMinContacts && hd.preferredContacts > 0)
                o.preferredMinContacts = hd.preferredContacts;
            if (o.scorer == defaults.scorer && !hd.scorer.empty())
                o.scorer = hd.scorer;
            if (!std::isfinite(o.fingerOpening))
                throwError("GraspGoalOptions.fingerOpening must be finite (rad; < 0 = from the target), got ",
                           o.fingerOpening);
            if (!(o.openingMargin >= 0.0) || !std::isfinite(o.openingMargin))
                throwError("GraspGoalOptions.openingMargin must be finite and >= 0 (m), got ", o.openingMargin);
            if (!o.approach.hand)
            {
                o.approach.validate();
                const HandGeometry straight = createHandModel(scene, target)->openGeometry();
                Opening open{0.0, straight};
                if (o.fingerOpening < 0.0)
                    open = automaticOpening(o, straight, scene, target, gt);
                else if (o.fingerOpening > 0.0)
                    open = {o.fingerOpening, createHandModel(scene, target, o.fingerOpening)->openGeometry()};
                o.grasp.fingerOpening = std::min(open.opening, scene->robot()->hand().maxOpening);
                o.approach.hand = o.grasp.fingerOpening > 0.0 ? open.hand : straight;
                // the arm reaches the pre-grasp with the straight fingers (they open there): they, reaching farther
                // than the opened ones, set the derived stand-off
                if (o.grasp.fingerOpening > 0.0 && o.approach.standoff < 0.0)
                    o.approach.standoff = straight.fingertipReach + o.approach.standoffClearance;
            }
            else
                o.grasp.fingerOpening = std::max(0.0, o.fingerOpening);
            // flat pads turned against the surface touch it at one edge each (ApproachOptions::maxClosingTurn)
            if (!std::isfinite(o.approach.maxClosingTurn) && hd.family == HandFamily::ParallelJaw)
                o.approach.maxClosingTurn = 0.0;
            o.approach = o.approach.resolved();
            return o;
        }
    }  // namespace

    GraspGoalRegion::ThreadData::ThreadData(const CollisionScene &scene, const CollisionScene &liftScene,
                                            std::uint_fast32_t seed, ompl::base::SpaceInformationPtr spaceInformation)
      : si(std::move(spaceInformation))
      , state(si->allocState())
      , preState(si->allocState())
      , robot(*scene.robot())
      , collision(scene)
      , liftCollision(liftScene)
      , rng(seed)
      , X_GL(scene.robot()->links().size())
    {
    }

    GraspGoalRegion::ThreadData::~ThreadData()
    {
        si->freeState(state);
        si->freeState(preState);
    }

    bool GraspGoalRegion::graspStateValid(const ompl::base::State *s) const
    {
        return graspStateChecker_ ? graspStateChecker_->isValid(s) : si_->isValid(s);
    }

    bool GraspGoalRegion::graspMotionValid(const ompl::base::State *a, const ompl::base::State *b) const
    {
        if (!graspStateChecker_)
            return si_->checkMotion(a, b);
        // the SpaceInformation's resolution, checked with the grasp-state checker
        const unsigned int n = std::max(1u, si_->getStateSpace()->validSegmentCount(a, b));
        ompl::base::State *x = si_->allocState();
        bool ok = true;
        for (unsigned int k = 1; k <= n && ok; ++k)
        {
            si_->getStateSpace()->interpolate(a, b, static_cast<double>(k) / n, x);
            ok = graspStateChecker_->isValid(x);
        }
        si_->freeState(x);
        return ok;
    }

    std::string GraspGoalRegion::tooWideReason() const
    {
        // the target's narrowest pinch against the widest the hand opens (failureReason only: not on a hot path)
        const std::vector<double> widths = pinchWidths(*graspTarget_, options_.approach);
        if (widths.empty())
            return "";
        const HandDescription &hd = scene_->robot()->hand();
        const bool opensWide = hd.family == HandFamily::Barrett && hd.maxOpening > 0.0;
        const double aperture = opensWide ? createHandModel(scene_, targetIndex_, hd.maxOpening)->openGeometry().aperture
                                          : options_.approach.hand->aperture;
        const double side = options_.approach.fingerClearance + (opensWide ? options_.openingMargin : 0.0);
        if (widths.front() <= aperture - 2.0 * side)
            return "";
        std::ostringstream os;
        os.precision(3);
        os << ": the narrowest width the fingers would close across is " << widths.front() << " m, wider than the open "
           << "hand's aperture " << aperture << " m less " << side << " m on each side";
        return os.str();
    }

    GraspGoalRegion::GraspGoalRegion(const ompl::base::SpaceInformationPtr &si, CollisionScenePtr scene,
                                     const std::string &target, GraspGoalOptions options)
      : ompl::base::GoalSampleableRegion(si)
      , scene_(std::move(scene))
      , target_(target)
      , targetIndex_(scene_ ? scene_->objectIndex(target) : -1)
      , graspTarget_(GraspTarget::create(requireTarget(scene_, target), options.abstraction, "GraspGoalRegion"))
      , primitive_(graspTarget_->approachParts().front().primitive)
      , X_WO_(graspTarget_->approachParts().front().X_WP)
      , options_(withHandGeometry(std::move(options), scene_, targetIndex_, *graspTarget_))
      , rules_(primitive_, options_.approach)
      , fallbackRules_(primitive_,
                       [this] {
                           ApproachOptions o = options_.approach;
                           o.circlePreshapeWeight = 1.0;
                           return o;
                       }())
      , data_([this] {
          std::uint_fast32_t seed;
          {
              std::lock_guard<std::mutex> lock(mutex_);
              seed = static_cast<std::uint_fast32_t>(seedRng_.uniformInt(1, std::numeric_limits<int>::max()));
          }
          return std::make_unique<ThreadData>(*scene_, *liftScene_, seed, si_);
      })
    {
        setThreshold(options_.threshold);
        if (options_.attemptsPerSample < 1)
            throwError("GraspGoalRegion: attemptsPerSample must be >= 1, got ", options_.attemptsPerSample);
        if (!(options_.liftCheckHeight >= 0.0) || !std::isfinite(options_.liftCheckHeight))
            throwError("GraspGoalRegion: liftCheckHeight must be finite and >= 0 (m), got ", options_.liftCheckHeight);
        if (options_.fallbackPinches < 0)
            throwError("GraspGoalRegion: fallbackPinches must be >= 0, got ", options_.fallbackPinches);
        if (options_.ikCollisionRetries < 0)
            throwError("GraspGoalRegion: ikCollisionRetries must be >= 0, got ", options_.ikCollisionRetries);
        if (options_.ikSeedCache < 0)
            throwError("GraspGoalRegion: ikSeedCache must be >= 0, got ", options_.ikSeedCache);
        if (options_.ikRedundancySamples < 1)
            throwError("GraspGoalRegion: ikRedundancySamples must be >= 1, got ", options_.ikRedundancySamples);
        if (options_.maxFailedAttempts < 1)
            throwError("GraspGoalRegion: maxFailedAttempts must be >= 1, got ", options_.maxFailedAttempts);
        if (options_.fallbackAttempts < 0)
            throwError("GraspGoalRegion: fallbackAttempts must be >= 0, got ", options_.fallbackAttempts);
        if (options_.circleFallbackAttempts < 0)
            throwError("GraspGoalRegion: circleFallbackAttempts must be >= 0, got ", options_.circleFallbackAttempts);
        if (!std::isfinite(options_.obstacleStopDistance))
            throwError("GraspGoalRegion: obstacleStopDistance must be finite, got ", options_.obstacleStopDistance);
        if (!(options_.slideStep > 0.0) || !(options_.contactGap >= 0.0))
            throwError("GraspGoalRegion: slideStep must be > 0 and contactGap >= 0");
        makeChecker();
        travelHand_ = checker_->hand().travelHand();
        // the approach parts (one for a primitive target), their rules numbered one after the other
        double cumulative = 0.0;
        int firstRule = 0;
        for (std::size_t k = 0; k < graspTarget_->approachParts().size(); ++k)
        {
            const ApproachPart &part = graspTarget_->approachParts()[k];
            PartRules pr{k == 0 ? rules_ : ApproachRules(part.primitive, options_.approach),
                         k == 0 ? fallbackRules_ : ApproachRules(part.primitive, fallbackRules_.options()), part.X_WP,
                         0.0, firstRule};
            // a part the hand does not fit for any rule is not sampled
            cumulative += pr.rules.empty() && pr.fallback.empty() ? 0.0 : part.weight;
            pr.cumulativeWeight = cumulative;
            firstRule += static_cast<int>(pr.rules.rules().size());
            for (const ApproachRuleInfo &info : pr.rules.rules())
                ruleOffsets_G_.push_back(options_.centreCirclePreshape && info.anyRoll && info.spread > 0.0
                                             ? checker_->hand().preshapeCentre_G(info.spread)
                                             : Eigen::Vector3d::Zero());
            parts_.push_back(std::move(pr));
        }
        for (std::size_t g = 0; g < scene_->robotGeometries().size(); ++g)
            if (scene_->robotGeometries()[g].isHand)
                handGeoms_.push_back(static_cast<int>(g));
        reach_ = computeArmReach(*scene_->robot());
        if (options_.analyticIk)
            analytic_ = computeAnalyticArmIk(*scene_->robot());
        liftScene_ = scene_->withObjectMode(target_, ObjectMode::Ignored);
        postGrasp_ = options_.postGrasp;
        if (options_.liftCheckHeight > 0.0)
        {
            postGrasp_.liftHeight = options_.liftCheckHeight;
            postGrasp_.minLiftHeight = std::min(postGrasp_.minLiftHeight, postGrasp_.liftHeight);
            postGrasp_.validate();
        }
    }

    std::string GraspGoalRegion::ruleName(int rule) const
    {
        for (std::size_t k = 0; k < parts_.size(); ++k)
        {
            const int local = rule - parts_[k].firstRule;
            if (local >= 0 && local < static_cast<int>(parts_[k].rules.rules().size()))
            {
                const std::string &name = parts_[k].rules.rules()[static_cast<std::size_t>(local)].name;
                return graspTarget_->isMesh() ? "part " + std::to_string(k) + ": " + name : name;
            }
        }
        return "";
    }

    void GraspGoalRegion::setAcceptance(const std::string &scorer, double minQuality, int minContacts)
    {
        if (minContacts < 1)
            throwError("GraspGoalRegion::setAcceptance: min_contacts must be >= 1, got ", minContacts);
        if (!std::isfinite(minQuality))
            throwError("GraspGoalRegion::setAcceptance: min_quality must be finite");
        createGraspScorer(scorer);  // validates the name
        if (scorer == options_.scorer && minQuality == options_.grasp.minScore && minContacts == options_.grasp.minContacts)
            return;
        options_.scorer = scorer;
        options_.grasp.minScore = minQuality;
        options_.grasp.minContacts = minContacts;
        makeChecker();
        clear();
    }

    void GraspGoalRegion::makeChecker()
    {
        GraspValidityOptions go = options_.grasp;
        const GraspTargetPtr target = graspTarget_;
        // a primitive's analytic normals; a mesh's come from FCL's nearest points on its triangles
        if (target->hasExactNormals())
            go.hand.inwardNormal = [target](const Eigen::Vector3d &p_W) { return target->inwardNormal(p_W); };
        // hand closing skips FCL queries against the target that the distance bound proves clear: it bounds the
        // distance to the target's collision geometry (the same shape, a frustum's inscribed polyhedron, a mesh
        // inside its bounding polytope) from below
        go.hand.targetDistance = [target](const Eigen::Vector3d &p_W) { return target->distanceLowerBound(p_W); };
        checker_ = std::make_shared<GraspValidityChecker>(scene_, target_, createGraspScorer(options_.scorer),
                                                          target->centerOfMass(), target->characteristicLength(), go);
    }

    namespace
    {
        /** An attempt that ended in IK: counted, and its error (m) kept if it is the closest so far. */
        void countIkFailure(GraspGoalStatistics &local, double error)
        {
            ++local.ikFailed;
            if (local.closestIkError < 0.0 || error < local.closestIkError)
                local.closestIkError = error;
        }
    }  // namespace

    void GraspGoalRegion::setIkPostureSeed(const ArmVector &q)
    {
        const RobotModel &model = *scene_->robot();
        if (!q.allFinite() || !model.withinArmLimits(q))
            throwError("GraspGoalRegion::setIkPostureSeed: the configuration must be finite and within the arm's "
                       "joint limits");
        postureSeed_ = q;
        havePostureSeed_ = true;
    }

    bool GraspGoalRegion::attempt(ThreadData &td, Grasp &grasp, GraspGoalStatistics &local, bool &passedOver) const
    {
        passedOver = false;
        ++local.attempts;
        // the part by weight (one for a primitive target; no draw then, the random stream stays as it was)
        std::size_t pi = 0;
        if (parts_.size() > 1)
        {
            const double u = td.rng.uniform01() * parts_.back().cumulativeWeight;
            while (pi + 1 < parts_.size() && parts_[pi].cumulativeWeight <= u)
                ++pi;
        }
        const PartRules &part = parts_[pi];
        ApproachCandidate cand = (circleFallbackActive_.load() ? part.fallback : part.rules).sample(td.rng);
        if (cand.rule < 0)
        {
            ++local.noCandidate;
            return false;
        }
        cand.rule += part.firstRule;
        const Eigen::Isometry3d X_WGc = part.X_WP * cand.X_OG;
        const Eigen::Vector3d &offset = ruleOffsets_G_[static_cast<std::size_t>(cand.rule)];
        // Reachability first (a few flops): when no pose of the whole slide (or of its centred variants, at most
        // |offset| away) can be reached by the arm, neither the slide nor IK are worth running.
        static const IkRequest ikDefaults;  // its tolerances
        if (!reach_.mayReachAlong(X_WGc, slideTravel(), ikDefaults.positionTolerance + offset.norm(),
                                  ikDefaults.orientationTolerance))
        {
            countIkFailure(local, reach_.violationAlong(X_WGc, slideTravel()));
            return false;
        }
        // IK before the slide (ikBeforeSlide): with the closed-form IK (microseconds) a candidate whose slide
        // cannot end in an arm configuration is dropped before the slide (tens of microseconds): the arm must
        // reach the pose at the surface point (about where the slide ends) or the stand-off pose.
        bool standoffClear = false;
        if (options_.ikBeforeSlide && options_.analyticIk && analytic_.valid && offset.squaredNorm() == 0.0)
        {
            // most blocked candidates are blocked at the stand-off already (the hand under the table): that test
            // first, it is the slide's first step
            prepareHand(td, cand.spread);
            bool touching = false;
            if (handBlocked(td, X_WGc, touching) || touching)
            {
                ++local.handBlocked;
                return false;
            }
            standoffClear = true;
            IkRequest pre;
            pre.analytic = &analytic_;
            pre.redundancySamples = 8;
            IkResult r;
            const auto tp = std::chrono::steady_clock::now();
            bool any = false;
            for (double s : {options_.approach.standoff, 0.0})
            {
                pre.X_WF = X_WGc;
                pre.X_WF.translation() += s * X_WGc.linear().col(2);
                if (solveIk(*scene_->robot(), td.robot, pre, td.rng, r))
                {
                    any = true;
                    break;
                }
            }
            local.timeIk += detail::secondsSince(tp);
            if (!any)
            {
                countIkFailure(local, r.positionError);
                return false;
            }
        }
        Eigen::Isometry3d X_WG;
        bool slid = false, centred = false;
        if (offset.squaredNorm() == 0.0)
            slid = slideToContact(X_WGc, cand.spread, X_WG, standoffClear);
        else
            // centred on the knuckle circle as far as the planning hand at the grasp pose stays off the target
            for (int k = 3; k >= 0 && !slid; --k)
            {
                Eigen::Isometry3d X_WG0 = X_WGc;
                X_WG0.translation() -= X_WG0.linear() * (offset * (k / 3.0));
                slid = slideToContact(X_WG0, cand.spread, X_WG) && (k == 0 || planningHandClear(td, X_WG));
                centred = slid && k > 0;
            }
        if (!slid)
        {
            ++local.handBlocked;
            return false;
        }
        const RobotModel &model = *scene_->robot();
        IkRequest req;
        req.X_WF = X_WG;
        req.maxAttempts = options_.ikAttempts;
        req.reach = &reach_;
        req.analytic = options_.analyticIk ? &analytic_ : nullptr;
        req.redundancySamples = options_.ikRedundancySamples;
        // restarts still 5 cm off after 20 iterations are given up (IkRequest::abandonAfter): first grasp 0.90-1.01x
        req.abandonAfter = 20;
        req.abandonError = 0.05;
        // seed: the cached solution of the nearest earlier grasp pose of this search (position, plus 0.05 m/rad)
        const unsigned long generation = generation_.load();
        if (td.generation != generation)
        {
            td.ikSeeds.clear();
            td.ikSeedNext = 0;
            td.generation = generation;
        }
        double bestSeed = std::numeric_limits<double>::infinity();
        for (const ThreadData::IkSeed &seed : td.ikSeeds)
        {
            const double d = (seed.X_WG.translation() - X_WG.translation()).norm() +
                             0.05 * Eigen::AngleAxisd(seed.X_WG.linear().transpose() * X_WG.linear()).angle();
            if (d < bestSeed)
            {
                bestSeed = d;
                req.seed = &seed.q;
            }
        }
        // no cached solution yet: the posture seed (GraspGoalOptions::ikPostureSeed; the closed form draws its
        // solutions over every branch instead)
        const bool posture = options_.ikPostureSeed && havePostureSeed_ && !(req.analytic && req.analytic->valid);
        bool postureUsed = false;
        if (posture && !req.seed)
        {
            req.seed = &postureSeed_;
            postureUsed = true;
        }
        IkResult ik;
        auto t0 = std::chrono::steady_clock::now();
        const bool ikOk = solveIk(model, td.robot, req, td.rng, ik);
        local.timeIk += detail::secondsSince(t0);
        if (!ikOk)
        {
            countIkFailure(local, ik.positionError);
            return false;
        }
        const Eigen::VectorXd preshape = checker_->hand().preshape(cand.spread);
        ompl::base::State *s = td.state;  // per-thread scratch: nothing is allocated per attempt
        bool armOk = false;
        for (int retry = 0;; ++retry)
        {
            ArmStateSpace::copyFromArm(ik.q, s);
            armOk = !inCollision(*scene_, td.collision, ik.q, preshape) && graspStateValid(s);
            if (armOk || retry >= options_.ikCollisionRetries)
                break;
            // the slide is paid for: another IK solution (another elbow / redundancy branch) may be clear: from the
            // posture seed if the first try did not start there, then random restarts only
            req.seed = posture && !postureUsed ? &postureSeed_ : nullptr;
            postureUsed = posture;
            t0 = std::chrono::steady_clock::now();
            const bool again = solveIk(model, td.robot, req, td.rng, ik);
            local.timeIk += detail::secondsSince(t0);
            if (!again)
                break;
        }
        if (!armOk)
        {
            ++local.armInCollision;
            return false;
        }
        if (options_.ikSeedCache > 0)
        {
            if (td.ikSeeds.size() < static_cast<std::size_t>(options_.ikSeedCache))
                td.ikSeeds.push_back({X_WG, ik.q});
            else
                td.ikSeeds[td.ikSeedNext] = {X_WG, ik.q};
            td.ikSeedNext = (td.ikSeedNext + 1) % static_cast<std::size_t>(options_.ikSeedCache);
        }
        GraspEvaluation &ev = td.evaluation;
        t0 = std::chrono::steady_clock::now();
        // with the squeeze test of pinches, before the score (a pinch that fails is not scored)
        const bool accepted = checker_->evaluate(ik.q, cand.spread, ev, true);
        local.timeScoring += detail::secondsSince(t0);
        const bool passOver =
            accepted && static_cast<int>(ev.contacts.size()) < options_.preferredMinContacts && !fallbackActive_.load();
        if (!accepted)
        {
            ++local.graspRejected;
            local.lastRejection = ev.reason;
            return false;
        }
        ArmVector preGrasp = ArmVector::Zero();
        if (passOver)
        {
            ++local.graspRejected;
            // a fixed text: assigning it reuses the string's capacity (no formatting per rejected attempt)
            local.lastRejection = "fewer contacts than preferredMinContacts (passed over until the fallback)";
            if (options_.fallbackPinches <= 0)
                return false;
            // otherwise kept in reserve for the fallback, its approach checked only if it is ever returned
            // (findGrasp)
        }
        else
        {
            bool preFailed = false, liftFailed = false;
            if (!checkApproach(td, X_WG, centred, preshape, ik.q, ev.qHand, local, preGrasp, preFailed,
                               liftFailed))
            {
                if (preFailed)
                    ++local.preGraspFailed;
                if (liftFailed)
                    ++local.liftFailed;
                return false;
            }
        }
        Grasp &out = passOver ? td.pending.grasp : grasp;
        out.q = ik.q;
        out.preGrasp = preGrasp;
        armForwardKinematics(model, td.robot, ik.q);
        out.X_WG = td.robot.X_WL[model.graspFrame()];  // the pose actually reached (IK tolerance)
        out.spread = cand.spread;
        out.preshape = preshape;
        out.handClosed = ev.qHand;
        out.contacts = ev.contacts;
        out.quality = ev.score;
        out.forceClosure = ev.forceClosure;
        out.formClosureMargin = ev.formClosureMargin;
        out.internalForceMargin = ev.internalForceMargin;
        out.rule = cand.rule;
        out.approachDistance = options_.approach.standoff;
        if (passOver)
        {
            td.pending.X_WGslide = X_WG;
            td.pending.centred = centred;
            passedOver = true;
            return false;
        }
        ++local.found;
        return true;
    }

    bool GraspGoalRegion::checkApproach(ThreadData &td, const Eigen::Isometry3d &X_WG, bool centred,
                                        const Eigen::VectorXd &preshape, const ArmVector &q,
                                        const Eigen::VectorXd &qHand, GraspGoalStatistics &local,
                                        ArmVector &preGrasp, bool &preFailed, bool &liftFailed) const
    {
        const RobotModel &model = *scene_->robot();
        preFailed = liftFailed = false;
        // Pre-grasp: IK seeded by the grasp state, then the straight approach back to the grasp.
        IkRequest preReq;
        preReq.X_WF = preGraspPose(X_WG);
        preReq.seed = &q;
        preReq.maxAttempts = 2;
        preReq.reach = &reach_;
        preReq.analytic = options_.analyticIk ? &analytic_ : nullptr;
        IkResult pre;
        const auto t0 = std::chrono::steady_clock::now();
        const bool preOk = solveIk(model, td.robot, preReq, td.rng, pre);
        local.timeIk += detail::secondsSince(t0);
        bool approachOk = preOk;
        if (preOk)
        {
            // The arm travels with the planning hand (the validity checker's); at the pre-grasp the spread
            // turns to the preshape, then the hand approaches along G z with the preshape.
            ompl::base::State *p = td.preState;
            ompl::base::State *s = td.state;
            ArmStateSpace::copyFromArm(pre.q, p);
            approachOk = si_->isValid(p);
            // A hand shifted onto the knuckle circle moves the planning hand (spread 0) off the palm axis too:
            // keep the straight approach valid for the planner's own checker as well (ompl_grasp's execution
            // path and its checks use it).
            if (approachOk && centred)
            {
                ArmStateSpace::copyFromArm(q, s);
                approachOk = graspMotionValid(p, s);
            }
            // the hand turns from the travel hand to the preshape (spread, finger opening) in steps of 0.1 rad
            const Eigen::VectorXd &travel = travelHand_;
            const double turn = (preshape - travel).cwiseAbs().maxCoeff();
            const int turnSteps = std::max(1, static_cast<int>(std::ceil(turn / 0.1)));
            for (int k = 1; k <= turnSteps && approachOk; ++k)
                approachOk = !inCollision(*scene_, td.collision, pre.q,
                                          travel + (preshape - travel) * (static_cast<double>(k) / turnSteps));
            const int n = std::max(2, static_cast<int>(std::ceil((pre.q - q).cwiseAbs().maxCoeff() / 0.01)));
            for (int k = 0; k <= n && approachOk; ++k)
            {
                const ArmVector qk = pre.q + (q - pre.q) * (static_cast<double>(k) / n);
                approachOk = !inCollision(*scene_, td.collision, qk, preshape);
            }
        }
        if (!approachOk)
        {
            preFailed = true;
            return false;
        }
        if (options_.liftCheckHeight > 0.0 && !liftFeasible(td, q, qHand))
        {
            liftFailed = true;
            local.lastRejection = td.postGrasp.reason;  // e.g. "no clearance to lift: ..."
            local.lastLiftRejection = td.postGrasp.reason;
            return false;
        }
        preGrasp = pre.q;
        return true;
    }

    void GraspGoalRegion::keepPinch(std::vector<PendingPinch> &list, const PendingPinch &p) const
    {
        const std::size_t cap = static_cast<std::size_t>(std::max(1, options_.fallbackPinches));
        std::size_t at = 0;
        while (at < list.size() && list[at].grasp.quality >= p.grasp.quality)
            ++at;
        if (at >= cap)
            return;
        if (list.size() < cap)
            list.emplace_back();
        for (std::size_t i = list.size() - 1; i > at; --i)
            list[i] = list[i - 1];  // copy-assignments reuse the vectors' capacity
        list[at] = p;
    }

    bool GraspGoalRegion::liftFeasible(ThreadData &td, const ArmVector &q, const Eigen::VectorXd &qHand) const
    {
        const RobotModel &model = *scene_->robot();
        attachObject(*liftScene_, td.liftCollision, targetIndex_, static_cast<int>(model.graspFrame()), q, qHand,
                     postGrasp_.attach, td.held);
        PostGraspContext context;
        context.scene = liftScene_.get();
        context.held = &td.held;
        context.reach = &reach_;
        context.analytic = options_.analyticIk && analytic_.valid ? &analytic_ : nullptr;
        PostGraspOptions o = postGrasp_;
        o.thin = false;  // feasibility only: the execution plans its own (thinned) waypoints
        return planPostGrasp(context, td.liftCollision, td.robot, td.rng, q, qHand, o, td.postGrasp);
    }

    bool GraspGoalRegion::findGrasp(Grasp &grasp, const std::function<bool()> &interrupted,
                                    GraspGoalStatistics *out) const
    {
        if (exhausted_)
            return false;
        const auto t0 = std::chrono::steady_clock::now();
        ThreadData &td = data_.local();
        GraspGoalStatistics local;
        bool ok = false;
        // passed-over grasps (closed and scored, but fewer than preferredMinContacts contacts): kept for the
        // fallback, and fallbackPinches of them activate it
        long pinchesNeeded = std::numeric_limits<long>::max();
        long failedBefore = 0;        // consecutive failed attempts before this call
        bool reserveBefore = false;   // a passed-over grasp is already kept
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (options_.fallbackPinches > 0)
                pinchesNeeded = options_.fallbackPinches - passedOverCount_;
            failedBefore = stats_.attempts - attemptsAtLastGrasp_;
            reserveBefore = !reserves_.empty();
        }
        td.reserves.clear();
        long passedHere = 0;
        for (int a = 0; a < options_.attemptsPerSample && !ok; ++a)
        {
            if (interrupted && interrupted())
                break;
            bool passed = false;
            ok = attempt(td, grasp, local, passed);
            if (passed)
            {
                ++passedHere;
                keepPinch(td.reserves, td.pending);
                if (passedHere >= pinchesNeeded)
                    break;
            }
            // the attempt-count fallbacks take effect at once, not at the end of this call: the next attempts
            // accept pinches (or sample the circle rules), and a kept pinch is returned right away
            const long failed = failedBefore + local.attempts;
            if (!ok && failed >= options_.circleFallbackAttempts)
                circleFallbackActive_ = true;
            if (!ok && failed >= options_.fallbackAttempts)
            {
                fallbackActive_ = true;
                if (!td.reserves.empty() || reserveBefore)
                    break;
            }
        }
        td.verifying.clear();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            for (const PendingPinch &p : td.reserves)
                keepPinch(reserves_, p);
            passedOverCount_ += passedHere;
            // the fallbacks (latched until clear()): after so many consecutive attempts without a grasp, or
            // (pinches) after fallbackPinches passed-over grasps
            const long sinceLastGrasp = ok ? 0 : stats_.attempts + local.attempts - attemptsAtLastGrasp_;
            if (sinceLastGrasp >= options_.fallbackAttempts ||
                (options_.fallbackPinches > 0 && passedOverCount_ >= options_.fallbackPinches))
                fallbackActive_ = true;
            if (sinceLastGrasp >= options_.circleFallbackAttempts)
                circleFallbackActive_ = true;
            // the pinch fallback is on: the kept pinches are checked to the end (outside the lock), best first
            if (!ok && fallbackActive_ && !reserves_.empty())
                td.verifying.swap(reserves_);
        }
        std::size_t verified = 0;
        for (; verified < td.verifying.size() && !ok; ++verified)
        {
            if (interrupted && interrupted())
                break;
            PendingPinch &p = td.verifying[verified];
            bool preFailed = false, liftFailed = false;
            if (checkApproach(td, p.X_WGslide, p.centred, p.grasp.preshape, p.grasp.q,
                              p.grasp.handClosed, local, p.grasp.preGrasp, preFailed, liftFailed))
            {
                grasp = p.grasp;
                ok = true;
                ++local.found;
            }
            else
            {
                local.preGraspFailed += preFailed ? 1 : 0;
                local.liftFailed += liftFailed ? 1 : 0;
            }
        }
        local.timeTotal = detail::secondsSince(t0);
        if (out)
        {
            out->attempts += local.attempts;
            out->found += local.found;
            out->timeIk += local.timeIk;
            out->timeScoring += local.timeScoring;
            out->timeTotal += local.timeTotal;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        for (std::size_t i = verified; i < td.verifying.size(); ++i)
            keepPinch(reserves_, td.verifying[i]);  // not checked yet: back in reserve
        stats_.attempts += local.attempts;
        stats_.noCandidate += local.noCandidate;
        stats_.handBlocked += local.handBlocked;
        stats_.ikFailed += local.ikFailed;
        stats_.armInCollision += local.armInCollision;
        stats_.graspRejected += local.graspRejected;
        stats_.preGraspFailed += local.preGraspFailed;
        stats_.liftFailed += local.liftFailed;
        stats_.found += local.found;
        stats_.timeIk += local.timeIk;
        stats_.timeScoring += local.timeScoring;
        stats_.timeTotal += local.timeTotal;
        if (local.closestIkError >= 0.0 && (stats_.closestIkError < 0.0 || local.closestIkError < stats_.closestIkError))
            stats_.closestIkError = local.closestIkError;
        if (!local.lastRejection.empty())
            stats_.lastRejection = local.lastRejection;
        if (!local.lastLiftRejection.empty())
            stats_.lastLiftRejection = local.lastLiftRejection;
        if (ok)
        {
            grasps_.push_back(grasp);
            attemptsAtLastGrasp_ = stats_.attempts;
        }
        if (!ok && grasps_.empty() && stats_.attempts >= options_.maxFailedAttempts)
            exhausted_ = true;
        return ok;
    }

}  // namespace ompl_grasp
