/* ompl_grasp: BiGrasp-RRT, a start tree plus a forest of goal trees rooted at grasps. */
#ifndef OMPL_GRASP_OMPL_PLUGINS_BI_GRASP_RRT_H
#define OMPL_GRASP_OMPL_PLUGINS_BI_GRASP_RRT_H

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/GraspGoalRegion.h"
#include "ompl_grasp/ompl_plugins/detail/GraspApproach.h"

namespace ompl_grasp
{
    OMPL_CLASS_FORWARD(BiGraspRRT);

    /** \brief Timing and counters of one solve (seconds), as the seed's breakdown asks. */
    struct GraspPlannerTiming
    {
        double total = 0.0;
        double rrt = 0.0;       ///< tree growth and connection (total minus the rest)
        double approach = 0.0;  ///< approach movements (hand slide, pre-grasp checks, Jacobian approach)
        double scoring = 0.0;   ///< hand closing + force closure + scorer
        double ik = 0.0;        ///< inverse kinematics for goal sampling
        long graspAttempts = 0;
        long goalRoots = 0;
        double graspQuality = 0.0;  ///< quality of the grasp the solution ends in
    };

    /** \brief BiGrasp-RRT (the seed's bidirectional Grasp-RRT): a start tree and a forest of goal trees, grown
        and connected RRT-Connect style.

        Goal roots come from the goal: with a GraspGoalRegion, GraspGoalRegion::findGrasp() gives a grasp whose
        pre-grasp (stand-off) state becomes a new root, and the solution path ends pre-grasp -> grasp state (the
        straight approach the region verified with the preshape). A new root is searched with probability
        `new_goal_probability` per iteration, or whenever the forest is empty; each new root is first offered to
        the start tree by one RRT-Connect connect step toward it (repeated range-long extensions until reached or
        trapped) before the trees alternate again. With any other
        GoalSampleableRegion the roots are its samples (a goal-forest RRT-Connect). Optionally
        (`grasp_probability` > 0, GraspGoalRegion only) a GraspRRT approach step from a random start-tree node is
        tried as an extra source of grasps.

        Defaults: range 0.075 x the space's maximum extent (~1 rad for the WAM), new_goal_probability 0.01.

        Parameters (declareParam): range, new_goal_probability, grasp_probability, approach_step_translation,
        approach_step_rotation, max_approach_steps, min_quality, min_contacts, scorer. Run properties (in
        getPlannerData, hence the Benchmark log) and progress properties: time_rrt, time_approach,
        time_scoring, time_ik REAL, grasp_attempts, goal_roots INTEGER, grasp_quality REAL.

        @par External documentation
        N. Vahrenkamp, M. Do, T. Asfour, R. Dillmann, Integrated grasp and motion planning, ICRA 2010,
        DOI: 10.1109/ROBOT.2010.5509377. J. J. Kuffner, S. M. LaValle, RRT-Connect, ICRA 2000,
        DOI: 10.1109/ROBOT.2000.844730. */
    class BiGraspRRT : public ompl::base::Planner
    {
    public:
        explicit BiGraspRRT(const ompl::base::SpaceInformationPtr &si);
        ~BiGraspRRT() override;

        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        void clear() override;
        void setup() override;
        void getPlannerData(ompl::base::PlannerData &data) const override;

        void setRange(double r)
        {
            maxDistance_ = r;
        }
        double getRange() const
        {
            return maxDistance_;
        }
        void setNewGoalProbability(double p);
        double getNewGoalProbability() const
        {
            return newGoalProbability_;
        }
        void setGraspProbability(double p);
        double getGraspProbability() const
        {
            return graspProbability_;
        }
        void setApproachStepTranslation(double v)
        {
            approach_.stepTranslation = v;
        }
        double getApproachStepTranslation() const
        {
            return approach_.stepTranslation;
        }
        /** \brief Degrees (the parameter is in degrees for readability; stored in rad). */
        void setApproachStepRotation(double deg)
        {
            approach_.stepRotation = deg * M_PI / 180.0;
        }
        double getApproachStepRotation() const
        {
            return approach_.stepRotation * 180.0 / M_PI;
        }
        void setMaxApproachSteps(int n)
        {
            approach_.maxSteps = n;
        }
        int getMaxApproachSteps() const
        {
            return approach_.maxSteps;
        }
        /** \brief Acceptance threshold on the scorer value. Setting min_quality, min_contacts or scorer
            makes the planner impose its three acceptance values on the GraspGoalRegion in solve(); while
            none was set, the planner adopts the region's own (GraspGoalOptions) and reports them. */
        void setMinQuality(double q)
        {
            minQuality_ = q;
            acceptanceSet_ = true;
        }
        double getMinQuality() const
        {
            return minQuality_;
        }
        void setMinContacts(int n)
        {
            minContacts_ = n;
            acceptanceSet_ = true;
        }
        int getMinContacts() const
        {
            return minContacts_;
        }
        /** \brief "epsilon" | "lp" | "harada"; throws ompl_grasp::Error otherwise. */
        void setScorer(const std::string &name);
        const std::string &getScorer() const
        {
            return scorer_;
        }

        /** \brief Breakdown of the last solve(). */
        GraspPlannerTiming timing() const;

    protected:
        BiGraspRRT(const ompl::base::SpaceInformationPtr &si, const std::string &name);

        struct Motion
        {
            ompl::base::State *state = nullptr;
            Motion *parent = nullptr;
            const ompl::base::State *root = nullptr;
            bool startTree = true;
            int grasp = -1;  ///< goal roots with a GraspGoalRegion: index into grasps_
        };
        using TreeData = std::shared_ptr<ompl::NearestNeighbors<Motion *>>;
        enum GrowState
        {
            TRAPPED,
            ADVANCED,
            REACHED
        };

        GrowState growTree(TreeData &tree, Motion *target, Motion *&added);
        /** Search one new goal root (a grasp's pre-grasp state, or a goal sample) and add it to the goal forest;
            nullptr when none was found (or \a ptc fired). */
        Motion *addGoalRoot(const ompl::base::PlannerTerminationCondition &ptc, GraspGoalRegion *region);
        bool tryApproach(const ompl::base::PlannerTerminationCondition &ptc, GraspGoalRegion &region, Motion *&last,
                         Grasp &grasp);
        /** Add the path start -> \a startSide -> (goal tree from \a goalSide, which holds the same state) -> goal root
            (-> grasp state for a grasp root) as the solution. */
        void buildSolution(Motion *startSide, Motion *goalSide, GraspGoalRegion *region);
        /** Add the start-tree path root -> \a last (a successful approach: \a last is the grasp state) as the
            solution and record the grasp's quality. Shared by BiGraspRRT and GraspRRT. */
        void addApproachSolution(Motion *last, const Grasp &grasp);
        /** RRT-Connect's connect step of the start tree toward \a goalMotion (a goal-tree node); on reaching it the
            solution is added and true returned. */
        bool connectStartTreeTo(const ompl::base::PlannerTerminationCondition &ptc, Motion *goalMotion,
                                GraspGoalRegion *region);
        void freeMemory();
        /** Impose the planner's acceptance parameters on the region if any was set, else adopt the region's. */
        void syncAcceptance(GraspGoalRegion &region);
        double distance(const Motion *a, const Motion *b) const
        {
            return si_->distance(a->state, b->state);
        }
        void publishTiming();
        void addStartStates();
        void finishTiming(std::chrono::steady_clock::time_point tStart, double totalBefore);

        ompl::base::StateSamplerPtr sampler_;
        TreeData tStart_, tGoal_;
        std::vector<Motion *> motions_;
        std::vector<Grasp> grasps_;
        double maxDistance_ = 0.0;
        /** Default of range as a fraction of the state space's maximum extent (the WAM: 0.075 * 13.1 rad ~ 1 rad). */
        static constexpr double kDefaultRangeFraction = 0.075;
        /** Default 0.01: a root search (IK, hand closing, approach checks: 0.5-2.5 ms on the bundled scenes) costs as
            much as 20-100 tree iterations; at 0.1 over half the time went into roots the trees never used. */
        double newGoalProbability_ = 0.01;
        double graspProbability_ = 0.0;
        double minQuality_ = 0.0;
        int minContacts_ = 3;
        std::string scorer_ = "epsilon";
        bool acceptanceSet_ = false;  ///< a min_quality / min_contacts / scorer parameter was set
        detail::ApproachSettings approach_;
        ompl::RNG rng_;
        std::unique_ptr<RobotData> robotData_;
        ompl::base::State *scratch_ = nullptr;  ///< interpolation target of growTree (no allocation per call)

        GraspPlannerTiming timing_;
        std::atomic<double> pTimeRrt_{0.0}, pTimeApproach_{0.0}, pTimeScoring_{0.0}, pTimeIk_{0.0}, pQuality_{0.0};
        std::atomic<long> pAttempts_{0}, pRoots_{0};
        std::pair<ompl::base::State *, ompl::base::State *> connectionPoint_{nullptr, nullptr};
    };
}  // namespace ompl_grasp

#endif
