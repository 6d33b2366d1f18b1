#include "ompl_grasp/ompl_plugins/GraspRRT.h"

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    GraspRRT::GraspRRT(const ompl::base::SpaceInformationPtr &si) : BiGraspRRT(si, "GraspRRT")
    {
        graspProbability_ = 0.1;
    }

    void GraspRRT::setup()
    {
        BiGraspRRT::setup();
        if (pdef_ && pdef_->getGoal() && !dynamic_cast<GraspGoalRegion *>(pdef_->getGoal().get()))
            throwError(getName(), ": the goal must be an ompl_grasp::GraspGoalRegion (GraspRRT needs the target object "
                                  "and the grasp scorer); use BiGraspRRT for other GoalSampleableRegions");
        if (!robotData_)
            throwError(getName(), ": the state space must be an ompl_grasp::ArmStateSpace");
    }

    ompl::base::PlannerStatus GraspRRT::solve(const ompl::base::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        const auto tStart = std::chrono::steady_clock::now();
        auto *region = dynamic_cast<GraspGoalRegion *>(pdef_->getGoal().get());
        if (!region)
        {
            OMPL_ERROR("%s: the goal must be an ompl_grasp::GraspGoalRegion", getName().c_str());
            return ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        }
        syncAcceptance(*region);
        const double totalBefore = timing_.total;
        addStartStates();
        if (tStart_->size() == 0)
        {
            OMPL_ERROR("%s: Motion planning start tree could not be initialized!", getName().c_str());
            return ompl::base::PlannerStatus::INVALID_START;
        }
        if (!sampler_)
            sampler_ = si_->allocStateSampler();
        auto *rmotion = new Motion();
        rmotion->state = si_->allocState();
        bool solved = false;
        while (!ptc)
        {
            // 1. extend RRT-Connect style toward a random state
            sampler_->sampleUniform(rmotion->state);
            Motion *added = nullptr;
            GrowState gs = ADVANCED;
            while (gs == ADVANCED && !ptc)
                gs = growTree(tStart_, rmotion, added);
            // 2. with probability grasp_probability: approach trajectory + scoring
            if (rng_.uniform01() < graspProbability_ && !ptc)
            {
                Motion *last = nullptr;
                Grasp g;
                if (tryApproach(ptc, *region, last, g))
                {
                    addApproachSolution(last, g);
                    solved = true;
                    break;
                }
            }
        }
        si_->freeState(rmotion->state);
        delete rmotion;
        finishTiming(tStart, totalBefore);
        OMPL_INFORM("%s: %u states, %ld grasp attempts, %s", getName().c_str(), tStart_->size(), timing_.graspAttempts,
                    solved ? "solved" : "no solution");
        return solved ? ompl::base::PlannerStatus::EXACT_SOLUTION : ompl::base::PlannerStatus::TIMEOUT;
    }
}  // namespace ompl_grasp
