#include "ompl_grasp/validity/ParallelJawHand.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    constexpr double ParallelJawHand::kPrismaticStep;
    constexpr double ParallelJawHand::kPrismaticTolerance;

    ParallelJawHand::ParallelJawHand(CollisionScenePtr scene, int target) : HandModel(std::move(scene), target)
    {
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        if (hand.family != HandFamily::ParallelJaw || hand.fingers.size() != 2)
            throwError(hand.source, ": ParallelJawHand needs a parallel_jaw description (2 fingers)");
        for (int k = 0; k < 2; ++k)
        {
            if (hand.fingers[k].jointIds.size() != 1)
                throwError(hand.source, ": field 'fingers[", k, "].joints': a parallel_jaw finger has 1 joint");
            joint_[k] = hand.fingers[k].jointIds[0];
            jointIndex_[k] = model.joints()[joint_[k]].index;
        }
    }

    Eigen::VectorXd ParallelJawHand::preshape(double) const
    {
        return scene_->robot()->openHand();
    }

    HandGeometry ParallelJawHand::openGeometry(double) const
    {
        const RobotModel &model = *scene_->robot();
        const Eigen::VectorXd open = preshape(0.0);
        HandGeometry out;
        double inner[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
        double side[2] = {0.0, 0.0};
        double tip = -std::numeric_limits<double>::infinity(), halfY = 0.0;
        for (int k = 0; k < 2; ++k)
        {
            const std::vector<Eigen::Vector3d> c = cornersInG(open, fingerGeoms_[static_cast<std::size_t>(k)]);
            if (c.empty())
                throwError(description().source, ": finger '", description().fingers[k].name,
                           "' has no collision geometry in the URDF");
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (const Eigen::Vector3d &p : c)
                mean += p / static_cast<double>(c.size());
            side[k] = mean.x() >= 0.0 ? 1.0 : -1.0;
            for (const Eigen::Vector3d &p : c)
            {
                inner[k] = std::min(inner[k], side[k] * p.x());
                tip = std::max(tip, p.z());
                halfY = std::max(halfY, std::abs(p.y()));
            }
        }
        if (side[0] == side[1] || !(inner[0] > 0.0) || !(inner[1] > 0.0))
            throwError(description().source, ": the open fingers must lie on both sides of the grasp frame's origin "
                                             "along its x axis (G x = the closing direction; inner extents ",
                       side[0] * inner[0], ", ", side[1] * inner[1], " m in ", model.source(), ")");
        // the palm's front face along G z (a palm without geometry: at the fingers' base, so fingerLength = reach)
        double palm = palmGeoms_.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d &p : cornersInG(open, palmGeoms_))
            palm = std::max(palm, p.z());
        out.aperture = inner[0] + inner[1];
        out.fingertipReach = tip;
        out.fingerLength = std::max(tip - palm, tip);
        out.pairHalfWidth = halfY;
        out.circleAperture = 0.0;
        out.circleMinWidth = 0.0;
        return out;
    }

    bool ParallelJawHand::close(const ArmVector &qArm, double, const HandCloseOptions &options, HandCloseData &data,
                                HandCloseResult &result) const
    {
        const RobotModel &model = *scene_->robot();
        const HandDescription &hand = model.hand();
        result.contacts.clear();
        result.obstacleHit = result.penetrating = result.interrupted = false;
        result.steps = 0;
        result.reason.clear();
        result.qHand = preshape(0.0);
        Eigen::VectorXd &q = result.qHand;
        updateRobotGeometry(*scene_, data.collision, qArm, q);
        if (openHandBlocked(options, data, result))
            return false;

        bool moving[2] = {true, true};
        while (moving[0] || moving[1])
        {
            if (options.interrupted && options.interrupted())
            {
                result.interrupted = true;
                result.reason = "interrupted";
                return false;
            }
            ++result.steps;
            for (int k = 0; k < 2; ++k)
            {
                if (!moving[k])
                    continue;
                const RobotJoint &j = model.joints()[joint_[k]];
                const int dir = hand.fingers[k].closeDirection;
                const bool prismatic = j.type == JointType::Prismatic;
                const double step = prismatic ? kPrismaticStep : (options.step > 0.0 ? options.step : 0.02);
                const double tol =
                    prismatic ? kPrismaticTolerance : (options.refineTolerance > 0.0 ? options.refineTolerance : 1e-3);
                const double q0 = q[jointIndex_[k]];
                const double limit = dir > 0 ? j.upper : j.lower;
                const double dq = dir > 0 ? std::min(step, limit - q0) : std::max(-step, limit - q0);
                if (!(std::abs(dq) > 1e-12))
                {
                    moving[k] = false;
                    continue;
                }
                auto blockedAt = [&](double t, bool &obs) {
                    q[jointIndex_[k]] = q0 + t * dq;
                    placeFinger(k, q, data);
                    return linkBlocked(fingerGeoms_[static_cast<std::size_t>(k)], options, data, obs);
                };
                bool obs = false;
                if (!blockedAt(1.0, obs))
                    continue;
                double lo = 0.0, hi = 1.0;
                while ((hi - lo) * std::abs(dq) > tol)
                {
                    const double mid = 0.5 * (lo + hi);
                    bool o = false;
                    if (blockedAt(mid, o))
                    {
                        hi = mid;
                        obs = o;
                    }
                    else
                        lo = mid;
                }
                bool o = false;
                blockedAt(lo, o);
                if (obs)
                    result.obstacleHit = true;
                moving[k] = false;
            }
        }
        collectContacts(options, data, result);
        if (result.obstacleHit)
            result.reason = "a finger stopped at an obstacle";
        return true;
    }
}  // namespace ompl_grasp
