/* ompl_grasp: goal region of force-closure grasps of a primitive target, sampled on demand. */
#ifndef OMPL_GRASP_GOALS_GRASP_GOAL_REGION_H
#define OMPL_GRASP_GOALS_GRASP_GOAL_REGION_H

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/util/ClassForward.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/detail/PerThread.h"
#include "ompl_grasp/goals/ApproachRules.h"
#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/state_spaces/IkSolver.h"
#include "ompl_grasp/validity/GraspValidityChecker.h"

namespace ompl_grasp
{
    /** \brief A found grasp: everything needed to execute it. Arm states are arm vectors of the planning
        space; X_WG is the grasp frame pose at the grasp state. */
    struct Grasp
    {
        ArmVector q = ArmVector::Zero();         ///< grasp state (hand open at the preshape, ~1 mm before contact)
        ArmVector preGrasp = ArmVector::Zero();  ///< stand-off state: the same pose moved back along -z of G
        Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
        double spread = 0.0;          ///< preshape (rad)
        Eigen::VectorXd preshape;     ///< hand vector of the open preshape
        Eigen::VectorXd handClosed;   ///< hand vector after closing
        std::vector<Contact> contacts;
        double quality = 0.0;         ///< scorer value
        bool forceClosure = false;
        double formClosureMargin = 0.0;
        double internalForceMargin = 0.0;
        int rule = -1;                ///< approach rule index (ApproachRules::rules())
        double approachDistance = 0.0;  ///< m, pre-grasp to grasp along G z
    };

    /** \brief Options of GraspGoalRegion. */
    struct GraspGoalOptions
    {
        ApproachOptions approach;          ///< approach rules (stand-off, aperture, jitter)
        GraspValidityOptions grasp;        ///< acceptance (contacts, closure, min score, hand closing)
        std::string scorer = "epsilon";    ///< "epsilon" | "lp" | "harada"
        int attemptsPerSample = 40;        ///< approach candidates tried per sampleGoal() call
        int maxFailedAttempts = 4000;      ///< with no grasp found yet, give up after this many attempts
        double slideStep = 0.004;          ///< m, step of the open-hand slide toward the object
        double contactGap = 1e-3;          ///< m, the grasp pose stops this far before first contact
        int ikAttempts = 4;                ///< IK restarts per candidate pose
        /** \brief Probability that sampleGoal() returns a cached grasp instead of searching a new one once
            grasps exist (it always searches while none exist, and reuses one when a search fails). */
        double reuseProbability = 0.0;
        /** \brief Goal tolerance: a state is within the region when poseDistance(X_WG(state), stored X_WG)
            <= threshold (m + 0.05 m/rad) and the grasp re-validates. */
        double threshold = 2e-3;
    };

    /** \brief Counters of what sampleGoal() tried (for reports and "why not" messages). */
    struct GraspGoalStatistics
    {
        long attempts = 0;
        long noCandidate = 0;       ///< no feasible approach rule
        long handBlocked = 0;       ///< open hand hits an obstacle on the approach line or never meets the target
        long ikFailed = 0;
        long armInCollision = 0;
        long graspRejected = 0;
        long preGraspFailed = 0;    ///< pre-grasp IK, validity or straight approach failed
        long found = 0;
        double closestIkError = -1.0;  ///< m, best position error among failed IK calls (-1: none)
        std::string lastRejection;     ///< last GraspValidityChecker reason
        double timeIk = 0.0;           ///< s
        double timeScoring = 0.0;      ///< s (hand closing + force closure + scorer)
        double timeTotal = 0.0;        ///< s inside sampleGoal
    };

    OMPL_CLASS_FORWARD(GraspGoalRegion);

    /** \brief Goal region of force-closure grasps of one primitive target, for any OMPL planner.

        sampleGoal(): draw an approach candidate (Miller-style rules of the primitive), slide the open hand
        from the stand-off along its approach axis until just before it touches the target (rejecting
        approaches where the hand meets an obstacle first), solve IK for the grasp frame, reject arm
        collisions, close the hand with GraspValidityChecker, solve IK for the stand-off pose seeded by the
        grasp state and check the straight approach, then store the Grasp and return its arm state. Runs in
        the calling thread, is thread-safe (per-thread kinematics/collision data, a mutex-protected grasp
        store) and deterministic given ompl::RNG's seed for a single calling thread.

        Distance: distanceGoal() = min over stored grasps of poseDistance(X_WG(state), grasp.X_WG) (m, with
        0.05 m per rad); isSatisfied() additionally re-validates the grasp at that state (hand closing and
        force closure) when the distance is within the threshold.

        Bounded failure: after maxFailedAttempts attempts without any grasp, couldSample() and
        maxSampleCount() report exhaustion and failureReason() says why (e.g. "target Can1 out of reach:
        closest IK error 0.23 m"). */
    class GraspGoalRegion : public ompl::base::GoalSampleableRegion
    {
    public:
        /** \param scene collision scene (the target must be an object of it with exactly one primitive).
            Throws Error for an unknown or multi-primitive target. */
        GraspGoalRegion(const ompl::base::SpaceInformationPtr &si, CollisionScenePtr scene, const std::string &target,
                        GraspGoalOptions options = {});

        void sampleGoal(ompl::base::State *st) const override;
        unsigned int maxSampleCount() const override;
        bool couldSample() const override;
        double distanceGoal(const ompl::base::State *st) const override;
        bool isSatisfied(const ompl::base::State *st, double *distance) const override;
        using ompl::base::GoalRegion::isSatisfied;

        /** \brief Search one new grasp (at most attemptsPerSample candidates, stopping early when
            \a interrupted returns true); true and the grasp on success. \a stats (optional) accumulates this
            call's counters and times (the region's statistics() get them too). Thread-safe. */
        bool findGrasp(Grasp &grasp, const std::function<bool()> &interrupted = {},
                       GraspGoalStatistics *stats = nullptr) const;

        /** \brief Replace the scorer ("epsilon" | "lp" | "harada") and the acceptance thresholds. Not
            thread-safe: call before planning (planners do it in setup()). Clears stored grasps when anything
            changed. Throws Error for an unknown scorer or minContacts < 1. */
        void setAcceptance(const std::string &scorer, double minQuality, int minContacts);

        /** \brief Number of stored grasps. */
        std::size_t graspCount() const;
        /** \brief Copy of stored grasp i. */
        Grasp grasp(std::size_t i) const;
        /** \brief The stored grasp whose arm state equals \a q (within 1e-9), or the nearest by pose distance
            within the threshold; false if none. */
        bool graspForState(const ArmVector &q, Grasp &out) const;
        /** \brief Store an externally found grasp (e.g. by GraspRRT's approach step). Thread-safe. */
        void addGrasp(const Grasp &grasp) const;

        /** \brief Forget stored grasps, statistics and exhaustion (keeps options). */
        void clear();

        GraspGoalStatistics statistics() const;
        /** \brief Human-readable reason why no grasp was found (empty if one was). */
        std::string failureReason() const;

        const GraspGoalOptions &options() const
        {
            return options_;
        }
        const CollisionScenePtr &collisionScene() const
        {
            return scene_;
        }
        const std::string &target() const
        {
            return target_;
        }
        int targetIndex() const
        {
            return targetIndex_;
        }
        const PrimitivePtr &primitive() const
        {
            return primitive_;
        }
        /** \brief Object pose X_WO of the target primitive. */
        const Eigen::Isometry3d &targetPose() const
        {
            return X_WO_;
        }
        const ApproachRules &approachRules() const
        {
            return rules_;
        }
        const GraspValidityChecker &graspChecker() const
        {
            return *checker_;
        }

        /** \brief Pre-grasp pose for a grasp pose (moved back by the stand-off along -z of G). */
        Eigen::Isometry3d preGraspPose(const Eigen::Isometry3d &X_WG) const;

        /** \brief Slide the open hand (preshape \a spread) from X_WG0 along +z of G until just before it
            touches the target. Returns false when an obstacle is met first or the target is never reached;
            otherwise \a X_WG is the grasp pose. Uses per-thread data. */
        bool slideToContact(const Eigen::Isometry3d &X_WG0, double spread, Eigen::Isometry3d &X_WG) const;

    private:
        struct ThreadData
        {
            ThreadData(const CollisionScene &scene, std::uint_fast32_t seed);
            RobotData robot;
            CollisionData collision;
            ompl::RNG rng;
            std::vector<Eigen::Isometry3d> X_GL;  ///< hand link poses in G for the current preshape
            double cachedSpread = -1.0;
        };

        bool attempt(ThreadData &td, Grasp &grasp, GraspGoalStatistics &local) const;
        void makeChecker();
        void prepareHand(ThreadData &td, double spread) const;
        bool handBlocked(ThreadData &td, const Eigen::Isometry3d &X_WG, bool &hitsTarget) const;

        CollisionScenePtr scene_;
        std::string target_;
        int targetIndex_ = -1;
        PrimitivePtr primitive_;
        Eigen::Isometry3d X_WO_ = Eigen::Isometry3d::Identity();
        GraspGoalOptions options_;
        ApproachRules rules_;
        GraspValidityCheckerPtr checker_;
        std::vector<int> handGeoms_;

        mutable std::mutex mutex_;  ///< protects grasps_, stats_, seedRng_
        mutable std::vector<Grasp> grasps_;
        mutable GraspGoalStatistics stats_;
        mutable ompl::RNG seedRng_;
        mutable std::atomic<bool> exhausted_{false};
        detail::PerThread<ThreadData> data_;
    };
}  // namespace ompl_grasp

#endif
