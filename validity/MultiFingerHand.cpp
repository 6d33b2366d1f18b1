#include "ompl_grasp/validity/MultiFingerHand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    constexpr double MultiFingerHand::kPrismaticStep;
    constexpr double MultiFingerHand::kPrismaticTolerance;
    constexpr int MultiFingerHand::kMaxFingers;
    constexpr int MultiFingerHand::kMaxJoints;

    MultiFingerHand::MultiFingerHand(CollisionScenePtr scene, int target) : HandModel(std::move(scene), target)
    {
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        if (hand.family != HandFamily::MultiFinger || hand.fingers.size() < 2)
            throwError(hand.source, ": MultiFingerHand needs a multi_finger description (at least 2 fingers)");
        if (hand.fingers.size() > static_cast<std::size_t>(kMaxFingers))
            throwError(hand.source, ": field 'fingers': a multi_finger hand has at most ", kMaxFingers, " fingers, got ",
                       hand.fingers.size());
        for (std::size_t i = 0; i < hand.fingers.size(); ++i)
            if (hand.fingers[i].jointIds.size() > static_cast<std::size_t>(kMaxJoints))
                throwError(hand.source, ": field 'fingers[", i, "].joints': a multi_finger finger has at most ", kMaxJoints,
                           " joints, got ", hand.fingers[i].jointIds.size());
        for (const FingerDescription &f : hand.fingers)
        {
            std::vector<int> depth;
            for (int l : f.linkIds)
            {
                int d = 0;
                for (int link = l; d == 0 && link >= 0 && model.links()[link].parentJoint >= 0;)
                {
                    const int j = model.links()[link].parentJoint;
                    const auto it = std::find(f.jointIds.begin(), f.jointIds.end(), j);
                    if (it != f.jointIds.end())
                        d = static_cast<int>(it - f.jointIds.begin()) + 1;
                    link = model.joints()[j].parentLink;
                }
                depth.push_back(d);
            }
            linkDepth_.push_back(std::move(depth));
        }
    }

    Eigen::VectorXd MultiFingerHand::preshape(double spread) const
    {
        const RobotModel &model = *scene_->robot();
        Eigen::VectorXd q = model.openHand();
        for (int j : description().preshapeJointIds)
        {
            const RobotJoint &rj = model.joints()[j];
            q[rj.index] = std::min(std::max(spread, rj.lower), rj.upper);
        }
        model.applyMimic(q);
        return q;
    }

    HandGeometry MultiFingerHand::openGeometry(double) const
    {
        const HandDescription &hand = description();
        const Eigen::VectorXd open = preshape(0.0);
        // per side of G's origin along x (0: x < 0, 1: x > 0): the nearest inner face of a finger there
        double inner[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        double tip = -std::numeric_limits<double>::infinity(), halfY = 0.0;
        for (std::size_t k = 0; k < hand.fingers.size(); ++k)
        {
            const std::vector<Eigen::Vector3d> c = cornersInG(open, fingerGeoms_[k]);
            if (c.empty())
                throwError(hand.source, ": finger '", hand.fingers[k].name, "' has no collision geometry in the URDF");
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d &p : c)
                mean += p / static_cast<double>(c.size());
            const int side = mean.x() >= 0.0 ? 1 : 0;
            const double sign = side ? 1.0 : -1.0;
            for (const Eigen::Vector3d &p : c)
            {
                inner[side] = std::min(inner[side], sign * p.x());
                tip = std::max(tip, p.z());
                halfY = std::max(halfY, std::abs(p.y()));
            }
        }
        if (!(inner[0] > 0.0) || !(inner[1] > 0.0) || !std::isfinite(inner[0]) || !std::isfinite(inner[1]))
            throwError(hand.source, ": the open fingers must lie on both sides of the grasp frame's origin along its x "
                                    "axis (G x = the closing direction; nearest inner faces at ",
                       -inner[0], " and ", inner[1], " m in ", scene_->robot()->source(), ")");
        double palm = palmGeoms_.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d &p : cornersInG(open, palmGeoms_))
            palm = std::max(palm, p.z());
        HandGeometry out;
        out.aperture = inner[0] + inner[1];
        out.fingertipReach = tip;
        out.fingerLength = std::max(tip - palm, tip);
        out.pairHalfWidth = halfY;
        out.circleAperture = 0.0;
        out.circleMinWidth = 0.0;
        return out;
    }

    bool MultiFingerHand::close(const ArmVector &qArm, double spread, const HandCloseOptions &options,
                                HandCloseData &data, HandCloseResult &result) const
    {
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        result.contacts.clear();
        result.obstacleHit = result.penetrating = result.interrupted = false;
        result.steps = 0;
        result.reason.clear();
        result.qHand = preshape(spread);
        Eigen::VectorXd &q = result.qHand;
        updateRobotGeometry(*scene_, data.collision, qArm, q);
        if (openHandBlocked(options, data, result))
            return false;

        // per finger: the first stoppedUpTo joints are stopped by a contact, atLimit's bits by their limits
        const std::size_t nf = hand.fingers.size();
        char moving[kMaxFingers];
        int stoppedUpTo[kMaxFingers];
        unsigned int atLimit[kMaxFingers];
        for (std::size_t f = 0; f < nf; ++f)
        {
            moving[f] = 1;
            stoppedUpTo[f] = 0;
            atLimit[f] = 0u;
        }
        double q0[kMaxJoints], dq[kMaxJoints];
        bool anyMoving = true;
        while (anyMoving)
        {
            if (options.interrupted && options.interrupted())
            {
                result.interrupted = true;
                result.reason = "interrupted";
                return false;
            }
            ++result.steps;
            anyMoving = false;
            for (std::size_t f = 0; f < nf; ++f)
            {
                if (!moving[f])
                    continue;
                const FingerDescription &fd = hand.fingers[f];
                const int nj = static_cast<int>(fd.jointIds.size());
                double maxDq = 0.0, tol = 0.0;
                for (int k = 0; k < nj; ++k)
                {
                    const RobotJoint &j = model.joints()[fd.jointIds[static_cast<std::size_t>(k)]];
                    q0[k] = q[j.index];
                    dq[k] = 0.0;
                    if (k < stoppedUpTo[f] || (atLimit[f] >> k & 1u))
                        continue;
                    const bool prismatic = j.type == JointType::Prismatic;
                    const double rate = fd.coupling.size() > static_cast<std::size_t>(k) ? fd.coupling[k] : 1.0;
                    const double step = rate * (prismatic ? kPrismaticStep : (options.step > 0.0 ? options.step : 0.02));
                    const double limit = fd.closeDirection > 0 ? j.upper : j.lower;
                    dq[k] = fd.closeDirection > 0 ? std::min(step, limit - q0[k]) : std::max(-step, limit - q0[k]);
                    if (!(std::abs(dq[k]) > 1e-12))
                    {
                        dq[k] = 0.0;
                        atLimit[f] |= 1u << k;
                        continue;
                    }
                    maxDq = std::max(maxDq, std::abs(dq[k]));
                    const double t = prismatic ? kPrismaticTolerance
                                               : (options.refineTolerance > 0.0 ? options.refineTolerance : 1e-3);
                    tol = tol > 0.0 ? std::min(tol, t) : t;
                }
                if (!(maxDq > 0.0))
                {
                    moving[f] = 0;
                    continue;
                }
                anyMoving = true;
                const std::vector<int> &depth = linkDepth_[f];
                // the most proximal link of the finger that is blocked at step fraction t (0: none)
                auto blockedAt = [&](double t, bool &obs) {
                    for (int k = 0; k < nj; ++k)
                        q[model.joints()[fd.jointIds[static_cast<std::size_t>(k)]].index] = q0[k] + t * dq[k];
                    model.applyMimic(q);
                    placeFinger(static_cast<int>(f), q, data);
                    for (std::size_t i = 0; i < fd.linkIds.size(); ++i)
                    {
                        bool o = false;
                        if (depth[i] > stoppedUpTo[f] && linkBlocked(linkGeoms_[static_cast<std::size_t>(fd.linkIds[i])],
                                                                     options, data, o))
                        {
                            obs = o;
                            return depth[i];
                        }
                    }
                    return 0;
                };
                bool obs = false;
                int blocked = blockedAt(1.0, obs);
                if (blocked == 0)
                    continue;
                double lo = 0.0, hi = 1.0;
                while ((hi - lo) * maxDq > tol)
                {
                    const double mid = 0.5 * (lo + hi);
                    bool o = false;
                    const int b = blockedAt(mid, o);
                    if (b > 0)
                    {
                        hi = mid;
                        blocked = b;
                        obs = o;
                    }
                    else
                        lo = mid;
                }
                bool o = false;
                blockedAt(lo, o);
                if (obs)
                    result.obstacleHit = true;
                // the joints that move the blocked link stop; the ones past it close on
                stoppedUpTo[f] = std::max(stoppedUpTo[f], blocked);
                if (stoppedUpTo[f] >= nj)
                    moving[f] = 0;
            }
        }
        collectContacts(options, data, result);
        if (result.obstacleHit)
            result.reason = "a finger stopped at an obstacle";
        return true;
    }
}  // namespace ompl_grasp
