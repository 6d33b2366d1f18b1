/* ompl_grasp: GraspGoalRegion as an OMPL goal (sampleGoal, distanceGoal, isSatisfied), its store of grasps, its
   statistics and failure reason. Split from GraspGoalRegion.cpp. */
#include "ompl_grasp/goals/GraspGoalRegion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <ompl/base/SpaceInformation.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"

namespace ompl_grasp
{
    void GraspGoalRegion::sampleGoal(ompl::base::State *st) const
    {
        ThreadData &td = data_.local();
        bool reuse = false;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            reuse = !grasps_.empty() && options_.reuseProbability > 0.0 && td.rng.uniform01() < options_.reuseProbability;
        }
        Grasp g;
        if (!reuse)
        {
            // Search until a grasp is found, or (none found yet) the attempt budget is exhausted, or (some
            // exist) one round failed: then reuse a stored grasp. OMPL's 1.5 PlannerInputStates warns for
            // every invalid sample, so the region does not hand out placeholders while it can still search.
            while (true)
            {
                if (findGrasp(g))
                {
                    ArmStateSpace::copyFromArm(g.q, st);
                    return;
                }
                if (exhausted_ || graspCount() > 0)
                    break;
            }
        }
        std::lock_guard<std::mutex> lock(mutex_);
        if (!grasps_.empty())
        {
            const std::size_t i = static_cast<std::size_t>(td.rng.uniformInt(0, static_cast<int>(grasps_.size()) - 1));
            ArmStateSpace::copyFromArm(grasps_[i].q, st);
            return;
        }
        // Nothing found: an out-of-bounds state (OMPL's PlannerInputStates skips it).
        double *v = st->as<ompl::base::RealVectorStateSpace::StateType>()->values;
        for (int i = 0; i < kArmDof; ++i)
            v[i] = std::numeric_limits<double>::quiet_NaN();
    }

    unsigned int GraspGoalRegion::maxSampleCount() const
    {
        if (!exhausted_)
            return std::numeric_limits<unsigned int>::max();
        std::lock_guard<std::mutex> lock(mutex_);
        return static_cast<unsigned int>(grasps_.size());
    }

    bool GraspGoalRegion::couldSample() const
    {
        return !exhausted_;
    }

    double GraspGoalRegion::distanceGoal(const ompl::base::State *st) const
    {
        ThreadData &td = data_.local();
        ArmVector q;
        ArmStateSpace::copyToArm(st, q);
        if (!q.allFinite())
            return std::numeric_limits<double>::infinity();
        armForwardKinematics(*scene_->robot(), td.robot, q);
        const Eigen::Isometry3d X = td.robot.X_WL[scene_->robot()->graspFrame()];
        double best = std::numeric_limits<double>::infinity();
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Grasp &g : grasps_)
            best = std::min(best, poseDistance(X, g.X_WG));
        if (grasps_.empty())
        {
            // no grasp yet: distance of the grasp frame to the target surface
            best = std::abs(graspTarget_->distanceLowerBound(X.translation()));
            best += 1.0;  // never below the threshold without a grasp
        }
        return best;
    }

    bool GraspGoalRegion::isSatisfied(const ompl::base::State *st, double *distance) const
    {
        const double d = distanceGoal(st);
        if (distance)
            *distance = d;
        if (!(d <= threshold_))
            return false;
        ArmVector q;
        ArmStateSpace::copyToArm(st, q);
        Grasp g;
        if (!graspForState(q, g))
            return false;
        GraspEvaluation ev;
        return checker_->evaluate(q, g.spread, ev);
    }

    std::size_t GraspGoalRegion::graspCount() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return grasps_.size();
    }

    Grasp GraspGoalRegion::grasp(std::size_t i) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (i >= grasps_.size())
            throwError("GraspGoalRegion::grasp: index ", i, " out of range (", grasps_.size(), " grasps)");
        return grasps_[i];
    }

    bool GraspGoalRegion::graspForState(const ArmVector &q, Grasp &out) const
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            for (const Grasp &g : grasps_)
                if ((g.q - q).cwiseAbs().maxCoeff() <= 1e-9)
                {
                    out = g;
                    return true;
                }
        }
        ThreadData &td = data_.local();
        armForwardKinematics(*scene_->robot(), td.robot, q);
        const Eigen::Isometry3d X = td.robot.X_WL[scene_->robot()->graspFrame()];
        double best = threshold_;
        bool found = false;
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Grasp &g : grasps_)
        {
            const double d = poseDistance(X, g.X_WG);
            if (d <= best)
            {
                best = d;
                out = g;
                found = true;
            }
        }
        return found;
    }

    void GraspGoalRegion::addGrasp(const Grasp &grasp) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        grasps_.push_back(grasp);
        ++stats_.found;
    }

    void GraspGoalRegion::clear()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        ++generation_;
        grasps_.clear();
        stats_ = GraspGoalStatistics();
        exhausted_ = false;
        fallbackActive_ = false;
        circleFallbackActive_ = false;
        attemptsAtLastGrasp_ = 0;
        reserves_.clear();
        passedOverCount_ = 0;
    }

    GraspGoalStatistics GraspGoalRegion::statistics() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return stats_;
    }

    std::string GraspGoalRegion::failureReason() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!grasps_.empty())
            return "";
        std::ostringstream os;
        os.precision(3);
        const GraspGoalStatistics &s = stats_;
        if (s.attempts == 0)
            return "no grasp searched yet";
        if (s.noCandidate == s.attempts)
            os << "target " << target_ << " (" << graspTarget_->describe() << ") does not fit the hand for any approach rule"
               << tooWideReason();
        else if (s.ikFailed > 0 && s.ikFailed + s.handBlocked + s.noCandidate == s.attempts && s.ikFailed >= s.handBlocked)
            os << "target " << target_ << " out of reach: closest IK error " << s.closestIkError << " m";
        else if (s.handBlocked == s.attempts)
            os << "target " << target_ << ": every approach is blocked by obstacles";
        else
        {
            os << "no grasp of " << target_ << " after " << s.attempts << " attempts (hand blocked " << s.handBlocked
               << ", IK failed " << s.ikFailed << ", arm in collision " << s.armInCollision << ", grasp rejected "
               << s.graspRejected << ", pre-grasp failed " << s.preGraspFailed << ", lift infeasible " << s.liftFailed
               << ")";
            if (s.closestIkError >= 0.0)
                os << "; closest IK error " << s.closestIkError << " m";
            if (!s.lastRejection.empty())
                os << "; last rejection: " << s.lastRejection;
            if (!s.lastLiftRejection.empty() && s.lastLiftRejection != s.lastRejection)
                os << "; last lift rejection: " << s.lastLiftRejection;
        }
        return os.str();
    }
}  // namespace ompl_grasp
