#include "ompl_grasp/ompl_plugins/PathShortcut.h"

#include <algorithm>
#include <cmath>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"

namespace ompl_grasp
{
    double polylineDuration(const std::vector<ArmVector> &waypoints, const TrajectoryLimits &limits)
    {
        double t = 0.0;
        for (std::size_t i = 0; i + 1 < waypoints.size(); ++i)
            t += segmentDuration(waypoints[i], waypoints[i + 1], limits);
        return t;
    }

    namespace
    {
        class MotionChecker
        {
        public:
            explicit MotionChecker(const ompl::base::SpaceInformationPtr &si)
              : si_(si), a_(si->allocState()), b_(si->allocState())
            {
            }
            ~MotionChecker()
            {
                si_->freeState(a_);
                si_->freeState(b_);
            }
            MotionChecker(const MotionChecker &) = delete;
            MotionChecker &operator=(const MotionChecker &) = delete;

            bool operator()(const ArmVector &a, const ArmVector &b)
            {
                ArmStateSpace::copyFromArm(a, a_);
                ArmStateSpace::copyFromArm(b, b_);
                return si_->checkMotion(a_, b_);
            }

        private:
            ompl::base::SpaceInformationPtr si_;
            ompl::base::State *a_, *b_;
        };

        /** Drop interior waypoints whose neighbours see each other when that saves time. */
        void dropWaypoints(std::vector<ArmVector> &path, const TrajectoryLimits &limits, double minGain,
                           MotionChecker &check)
        {
            std::size_t k = 1;
            while (k + 1 < path.size())
            {
                const double before = segmentDuration(path[k - 1], path[k], limits) +
                                      segmentDuration(path[k], path[k + 1], limits);
                const double after = segmentDuration(path[k - 1], path[k + 1], limits);
                if (after < before - minGain && check(path[k - 1], path[k + 1]))
                    path.erase(path.begin() + static_cast<std::ptrdiff_t>(k));
                else
                    ++k;
            }
        }

        /** The same with the blended duration of the whole path (not additive over segments). */
        void dropWaypointsBlended(std::vector<ArmVector> &path, const TrajectoryLimits &limits, double minGain,
                                  MotionChecker &check, std::vector<ArmVector> &candidate)
        {
            std::size_t k = 1;
            double current = blendedPathDuration(path, limits);
            while (k + 1 < path.size())
            {
                candidate = path;
                candidate.erase(candidate.begin() + static_cast<std::ptrdiff_t>(k));
                const double after = blendedPathDuration(candidate, limits);
                if (after < current - minGain && check(path[k - 1], path[k + 1]))
                {
                    path.swap(candidate);
                    current = after;
                }
                else
                    ++k;
            }
        }
    }  // namespace

    std::vector<ArmVector> shortcutForDuration(const ompl::base::SpaceInformationPtr &si,
                                               const std::vector<ArmVector> &waypoints,
                                               const TrajectoryLimits &limits, ompl::RNG &rng,
                                               const DurationShortcutOptions &options)
    {
        limits.validate();
        if (options.attempts < 0)
            throwError("DurationShortcutOptions.attempts: expected >= 0, got ", options.attempts);
        if (!(options.minGain >= 0.0) || !std::isfinite(options.minGain))
            throwError("DurationShortcutOptions.minGain: expected a finite value >= 0 (s), got ", options.minGain);
        for (std::size_t i = 0; i < waypoints.size(); ++i)
            if (!waypoints[i].allFinite())
                throwError("shortcutForDuration: waypoint ", i, " is not finite");
        if (!si)
            throwError("shortcutForDuration: no SpaceInformation");
        std::vector<ArmVector> path = waypoints;
        if (path.size() < 3)
            return path;
        MotionChecker check(si);
        std::vector<ArmVector> candidate;
        auto drop = [&] {
            if (options.blended)
                dropWaypointsBlended(path, limits, options.minGain, check, candidate);
            else
                dropWaypoints(path, limits, options.minGain, check);
        };
        drop();
        for (int attempt = 0; attempt < options.attempts && path.size() >= 3; ++attempt)
        {
            const int segments = static_cast<int>(path.size()) - 1;
            int i = rng.uniformInt(0, segments - 1);
            int j = rng.uniformInt(0, segments - 1);
            if (i == j)
                continue;
            if (i > j)
                std::swap(i, j);
            const double s1 = rng.uniform01();
            const double s2 = rng.uniform01();
            const ArmVector p = path[i] + s1 * (path[i + 1] - path[i]);
            const ArmVector q = path[j] + s2 * (path[j + 1] - path[j]);
            candidate.assign(path.begin(), path.begin() + i + 1);
            candidate.push_back(p);
            candidate.push_back(q);
            candidate.insert(candidate.end(), path.begin() + j + 1, path.end());
            bool shorter;
            if (options.blended)
                shorter = blendedPathDuration(candidate, limits) < blendedPathDuration(path, limits) - options.minGain;
            else
            {
                // rest-to-rest durations add up over segments: compare only the replaced part
                double before = 0.0;
                for (int k = i; k <= j; ++k)
                    before += segmentDuration(path[k], path[k + 1], limits);
                const double after = segmentDuration(path[i], p, limits) + segmentDuration(p, q, limits) +
                                     segmentDuration(q, path[j + 1], limits);
                shorter = after < before - options.minGain;
            }
            if (shorter && check(p, q))
                path.swap(candidate);
        }
        drop();
        path.front() = waypoints.front();
        path.back() = waypoints.back();
        return path;
    }
}  // namespace ompl_grasp
