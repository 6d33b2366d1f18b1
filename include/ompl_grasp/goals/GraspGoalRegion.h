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
#include "ompl_grasp/goals/GraspTarget.h"
#include "ompl_grasp/goals/PostGraspMotion.h"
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
        AbstractionOptions abstraction;    ///< how a mesh target is abstracted into approach parts (seeded)
        GraspValidityOptions grasp;        ///< acceptance (contacts, closure, min score, hand closing)
        std::string scorer = "epsilon";    ///< "epsilon" | "lp" | "harada"
        /** \brief How far (rad) the preshapes open the fingers beyond the travel hand (barrett hands with
            HandDescription::maxOpening > 0). < 0 (default): from the target (0 when it fits the travel hand's
            aperture, else the smallest opening leaving fingerClearance + openingMargin per side); >= 0: that
            opening. Used only when approach.hand is unset (measured from the model). */
        double fingerOpening = -1.0;
        /** \brief Gap (m, >= 0) per side, beyond ApproachOptions::fingerClearance, that an automatic finger opening
            leaves between the object and the opened fingers (room for the approach jitter). */
        double openingMargin = 0.01;
        int attemptsPerSample = 40;        ///< approach candidates tried per sampleGoal() call
        int maxFailedAttempts = 4000;      ///< with no grasp found yet, give up after this many attempts
        double slideStep = 0.004;          ///< m, step of the open-hand slide toward the object
        /** \brief During the slide, skip the (hand geometry, object) pairs that cheap distance bounds prove apart
            at a step. Same result as checking every pair (false, for verification), at about half the cost. */
        bool slideSkipsClearPairs = true;
        double contactGap = 1e-3;          ///< m, the grasp pose stops this far before first contact
        int ikAttempts = 4;                ///< IK restarts per candidate pose
        /** \brief IK re-solves (>= 0, random restarts) when a slid grasp pose's arm is in collision, before the
            candidate is given up: the slide is the expensive part, and a redundant arm often has a clear elbow. */
        int ikCollisionRetries = 2;
        /** \brief Collision-free grasp-pose IK solutions kept per thread (until clear()); a new grasp pose's IK
            starts from the one nearest in pose, then restarts randomly. The candidates of one search lie around
            one object, so a neighbour's solution is a few iterations away. 0: random starts only. */
        int ikSeedCache = 8;
        /** \brief With the numerical IK: start a grasp pose's IK from the posture seed
            (GraspGoalRegion::setIkPostureSeed(), e.g. the start state) while the seed cache is empty, and retry an
            arm in collision from it before the random restarts. The closed-form IK ignores it. */
        bool ikPostureSeed = true;
        /** \brief Solve the grasp-pose, pre-grasp and lift IK in closed form (AnalyticArmIk) when the arm has a
            spherical shoulder and wrist (the WAM): ikRedundancySamples values of the third joint per grasp pose,
            exact solutions; seeded calls keep the solution nearest the seed. Otherwise the numeric solver. */
        bool analyticIk = true;
        int ikRedundancySamples = 16;  ///< q3 values per closed-form grasp-pose IK (>= 1)
        /** \brief With the closed-form IK: drop a two-opposing-one candidate before its slide when the arm reaches
            neither the surface pose nor the stand-off pose (a few microseconds against the slide's tens). The slide
            could end elsewhere, so a few candidates the full search would keep are lost (docs/BENCHMARKS.md). */
        bool ikBeforeSlide = true;
        /** \brief Centre circle-preshape grasps (spread > 0, free roll) on the circle through the three knuckles
            instead of the palm axis (the BH8-280's knuckles are 0.05 m and ~0.072 m off the axis, so F3 would
            touch first and push the object out). The shift is computed from the model at the rule's preshape
            (approachOffset()); where the planner's travel hand would then intersect the target it is reduced to
            2/3, 1/3, 0 (one more slide each), and the straight approach must pass SpaceInformation::checkMotion. */
        bool centreCirclePreshape = true;
        /** \brief A slide stopped by an obstacle (the table under a small object) still yields a grasp pose,
            contactGap before it, when G is at most this far (m; < 0 disables) outside the target's surface or the
            open fingertips are past the target's centre: the hand envelops objects lower than its fingers instead
            of pinching their tops. Fingers that stop at the obstacle are still rejected by the closing. */
        double obstacleStopDistance = 0.02;
        /** \brief Height (m, >= 0; 0 disables) the grasp must be liftable to: planPostGrasp() (lift by the free
            height above, at least postGrasp.minLiftHeight; where that is short, a retreat along -z of G and a raise)
            with the target attached and checked against the scene and the arm. 0.1 m: where ompl_grasp_plan's
            execution ends. */
        double liftCheckHeight = 0.1;
        /** \brief Settings of the post-grasp check (lift clearance, retreat; postGrasp.liftHeight is replaced by
            liftCheckHeight). */
        PostGraspOptions postGrasp;
        /** \brief Grasps with fewer contacts than this are passed over until a fallback (fallbackAttempts,
            fallbackPinches) is active; <= grasp.minContacts disables it. Enclosing grasps hold in physics far
            more often than fingertip pinches (docs/BENCHMARKS.md "Figures behind option defaults"). */
        int preferredMinContacts = 4;
        /** \brief Consecutive attempts without a grasp (>= 0) after which the region accepts (until clear())
            grasps with fewer than preferredMinContacts contacts. */
        int fallbackAttempts = 50;
        /** \brief Passed-over pinches (>= 0; 0 disables) that activate the fallback as well. Pinches that pass
            closing and scoring are kept in reserve; on activation the reserves are checked to the end (pre-grasp,
            approach, lift) best score first and the first that passes is returned. Objects that admit mostly
            pinches get a grasp sooner; where enclosing grasps are common a pinch wins with probability
            1/2^fallbackPinches. */
        int fallbackPinches = 3;
        /** \brief Consecutive attempts without a grasp (>= 0) after which the region also samples (until clear())
            the circle-preshape rules at Miller's weights (fallbackApproachRules(); the same rules as
            approachRules() unless ApproachOptions::circlePreshapeWeight was lowered from its default 1). */
        int circleFallbackAttempts = 300;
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
        long liftFailed = 0;        ///< the post-grasp motion (GraspGoalOptions::liftCheckHeight) is infeasible
        long found = 0;
        double closestIkError = -1.0;  ///< m, best position error among failed IK calls (-1: none)
        std::string lastRejection;     ///< last GraspValidityChecker or post-grasp (lift, retreat) reason
        std::string lastLiftRejection; ///< last post-grasp (lift, retreat, raise) reason, kept apart so it is not hidden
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

        /** \brief Check grasp states (and a centred grasp's straight approach) with \a checker instead of the
            SpaceInformation's validity checker; null (the default) restores that. For a moving target
            (GraspProblem::setTargetTime): the planner's checker then also holds the volume the target sweeps before
            the interception, which the hand at the grasp must enter. Not thread-safe: call before planning. */
        void setGraspStateChecker(ompl::base::StateValidityCheckerPtr checker)
        {
            graspStateChecker_ = std::move(checker);
        }

        /** \brief The arm configuration the grasp-pose IK starts from while the IK seed cache has no solution
            near the pose (the robot's current state, as MoveIt seeds IK; GraspProblem sets its start state). A
            natural posture's neighbours are usually clear of the support and of the robot itself, where a random
            restart's solution is often folded into them. Not thread-safe: set it before planning. Throws Error for
            a configuration that is not finite or outside the arm's joint limits. */
        void setIkPostureSeed(const ArmVector &q);

        /** \brief The reachability prefilter and the closed-form IK of the robot's grasp frame the region uses
            (the latter may be invalid: then solveIk ignores it). */
        const ArmReach &armReach() const
        {
            return reach_;
        }
        const AnalyticArmIk &analyticIk() const
        {
            return analytic_;
        }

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
        /** \brief The target: its approach parts, the bounds of its real surface and (mesh) its abstraction. */
        const GraspTargetPtr &graspTarget() const
        {
            return graspTarget_;
        }
        /** \brief The primitive of the first approach part (the target itself when it is a primitive). */
        const PrimitivePtr &primitive() const
        {
            return primitive_;
        }
        /** \brief Pose X_WO of primitive() (the first approach part). */
        const Eigen::Isometry3d &targetPose() const
        {
            return X_WO_;
        }
        /** \brief The rules of the first approach part (see approachRules(std::size_t) for the others). */
        const ApproachRules &approachRules() const
        {
            return rules_;
        }
        /** \brief Number of approach parts (1 for a primitive target). */
        std::size_t approachPartCount() const
        {
            return parts_.size();
        }
        /** \brief The rules of approach part \a part (< approachPartCount()). */
        const ApproachRules &approachRules(std::size_t part) const
        {
            return parts_.at(part).rules;
        }
        /** \brief Name of a Grasp::rule: rule indices number the rules of all parts in part order; for a mesh target
            the name is prefixed by the part ("part 1: box_face_short_side"). "" for an unknown index. */
        std::string ruleName(int rule) const;
        /** \brief The rules sampled after GraspGoalOptions::fallbackAttempts attempts without a grasp (the
            same rule table as approachRules(), circle-preshape rules at Miller's weights). */
        const ApproachRules &fallbackApproachRules() const
        {
            return fallbackRules_;
        }
        /** \brief Whether grasps with fewer than GraspGoalOptions::preferredMinContacts contacts are accepted now
            (reset by clear()). */
        bool acceptingPinches() const
        {
            return fallbackActive_.load();
        }
        /** \brief Whether sampling currently uses fallbackApproachRules() (reset by clear()). */
        bool usingFallbackRules() const
        {
            return circleFallbackActive_.load();
        }
        /** \brief Offset p_GA (m, in the grasp frame G, z = 0) at which the approach line of \a rule's candidates
            passes the hand: the sampled pose X_OG of ApproachRules is moved by -R_OG p_GA, so the point of the
            object that was on the G z axis ends up at p_GA. Zero for rules without a free roll or when
            GraspGoalOptions::centreCirclePreshape is off; zero for an unknown rule index. */
        Eigen::Vector3d approachOffset(int rule) const
        {
            return rule >= 0 && rule < static_cast<int>(ruleOffsets_G_.size()) ? ruleOffsets_G_[rule]
                                                                                : Eigen::Vector3d::Zero();
        }
        const GraspValidityChecker &graspChecker() const
        {
            return *checker_;
        }

        /** \brief Pre-grasp pose for a grasp pose (moved back by the stand-off along -z of G; with opened fingers also
            by the depth of G inside the target, so that the straight travel hand is clear of it there). */
        Eigen::Isometry3d preGraspPose(const Eigen::Isometry3d &X_WG) const;

        /** \brief Slide the open hand (preshape \a spread) from X_WG0 along +z of G until just before it
            touches the target. Returns false when an obstacle is met first (unless the grasp frame is then within
            GraspGoalOptions::obstacleStopDistance of the target: the slide ends just before the obstacle) or the
            target is never reached; otherwise \a X_WG is the grasp pose. \a standoffClear: the caller has
            already found the hand free of obstacles and target at X_WG0 (the slide's first test is skipped).
            Uses per-thread data. */
        bool slideToContact(const Eigen::Isometry3d &X_WG0, double spread, Eigen::Isometry3d &X_WG,
                            bool standoffClear = false) const;

    private:
        /** A passed-over pinch: closed and scored, its approach (pre-grasp, lift) not checked yet. */
        struct PendingPinch
        {
            Grasp grasp;  ///< everything but preGrasp
            Eigen::Isometry3d X_WGslide = Eigen::Isometry3d::Identity();  ///< the slid pose (pre-grasp from it)
            bool centred = false;  ///< shifted onto the knuckle circle (the approach is then motion-checked)
        };

        struct ThreadData
        {
            ThreadData(const CollisionScene &scene, const CollisionScene &liftScene, std::uint_fast32_t seed,
                       ompl::base::SpaceInformationPtr si);
            ~ThreadData();
            ThreadData(const ThreadData &) = delete;
            ThreadData &operator=(const ThreadData &) = delete;
            ompl::base::SpaceInformationPtr si;     ///< owns the two scratch states below
            ompl::base::State *state = nullptr;     ///< scratch: the candidate grasp state
            ompl::base::State *preState = nullptr;  ///< scratch: the candidate pre-grasp state
            GraspEvaluation evaluation;             ///< scratch: hand closing and scoring (reuses its capacity)
            PendingPinch pending;                   ///< scratch: the passed-over pinch of the last attempt()
            std::vector<PendingPinch> reserves;     ///< passed-over pinches of one findGrasp() call (best first)
            std::vector<PendingPinch> verifying;    ///< the region's reserves taken out for checking
            RobotData robot;
            CollisionData collision;
            CollisionData liftCollision;  ///< for liftScene_
            PostGraspMotion postGrasp;    ///< scratch of liftFeasible()
            AttachedObject held;          ///< scratch of liftFeasible(): the target attached at the grasp
            ompl::RNG rng;
            std::vector<Eigen::Isometry3d> X_GL;  ///< hand link poses in G for the current preshape
            double cachedSpread = -1.0;
            std::vector<Eigen::Isometry3d> X_GL_plan;  ///< hand link poses in G for the planning hand vector
            Eigen::VectorXd cachedPlanHand;            ///< the planning hand vector X_GL_plan is for
            std::vector<double> slideFreeUntil;  ///< per (hand geometry, object): slide position proven free until
            /** Recent collision-free grasp-pose IK solutions (GraspGoalOptions::ikSeedCache), a ring. */
            struct IkSeed
            {
                Eigen::Isometry3d X_WG;
                ArmVector q;
            };
            std::vector<IkSeed> ikSeeds;
            std::size_t ikSeedNext = 0;
            unsigned long generation = 0;  ///< generation_ the seeds belong to
        };

        bool attempt(ThreadData &td, Grasp &grasp, GraspGoalStatistics &local, bool &passedOver) const;
        /** The approach of a closed grasp: pre-grasp IK and the straight approach to q, then the lift check.
            Fills preGrasp; false with preFailed or liftFailed set. */
        bool checkApproach(ThreadData &td, const Eigen::Isometry3d &X_WG, bool centred,
                           const Eigen::VectorXd &preshape, const ArmVector &q, const Eigen::VectorXd &qHand,
                           GraspGoalStatistics &local, ArmVector &preGrasp, bool &preFailed,
                           bool &liftFailed) const;
        /** Inserts \a p into \a list (best quality first), keeping at most max(1, fallbackPinches). */
        void keepPinch(std::vector<PendingPinch> &list, const PendingPinch &p) const;
        void makeChecker();
        void prepareHand(ThreadData &td, double spread) const;
        bool handBlocked(ThreadData &td, const Eigen::Isometry3d &X_WG, bool &hitsTarget) const;
        bool slideStepBlocked(ThreadData &td, const Eigen::Isometry3d &X_WG, double s, bool &hitsTarget) const;
        bool handTouchesTarget(ThreadData &td, const Eigen::Isometry3d &X_WG,
                               const std::vector<Eigen::Isometry3d> &X_GL) const;
        bool planningHandClear(ThreadData &td, const Eigen::Isometry3d &X_WG) const;
        /** The post-grasp motion (lift, retreat, raise; GraspGoalOptions::liftCheckHeight) from grasp state \a q with
            the closed hand \a qHand, the target attached. */
        bool liftFeasible(ThreadData &td, const ArmVector &q, const Eigen::VectorXd &qHand) const;
        /** Longest open-hand slide from the stand-off (m). */
        double slideTravel() const;

        /** grasp-state validity: si_'s own checker, or graspStateChecker_ when set */
        bool graspStateValid(const ompl::base::State *s) const;
        /** the straight motion a -> b (centred approach) valid for the grasp-state checker */
        bool graspMotionValid(const ompl::base::State *a, const ompl::base::State *b) const;

        ompl::base::StateValidityCheckerPtr graspStateChecker_;
        CollisionScenePtr scene_;
        std::string target_;
        int targetIndex_ = -1;
        GraspTargetPtr graspTarget_;
        PrimitivePtr primitive_;
        Eigen::Isometry3d X_WO_ = Eigen::Isometry3d::Identity();
        GraspGoalOptions options_;
        /** ": the narrowest width ... wider than the open hand's aperture ..." when the target's narrowest pinch
            exceeds the widest the hand opens (less the clearances), else "". */
        std::string tooWideReason() const;
        Eigen::VectorXd travelHand_;  ///< the hand the arm travels with (HandModel::travelHand())
        ApproachRules rules_;
        ApproachRules fallbackRules_;
        /** One approach part's rules (the first is rules_ / fallbackRules_), its pose and where its rules start in
            the numbering of Grasp::rule. */
        struct PartRules
        {
            ApproachRules rules;
            ApproachRules fallback;
            Eigen::Isometry3d X_WP;
            double cumulativeWeight;
            int firstRule;
        };
        std::vector<PartRules> parts_;
        GraspValidityCheckerPtr checker_;
        std::vector<int> handGeoms_;
        std::vector<Eigen::Vector3d> ruleOffsets_G_;  ///< approachOffset() per rule
        std::shared_ptr<const CollisionScene> liftScene_;  ///< the scene with the target held (ignored)
        PostGraspOptions postGrasp_;  ///< options_.postGrasp with liftHeight = liftCheckHeight
        ArmReach reach_;  ///< reachability prefilter of the robot's grasp frame (computeArmReach)
        AnalyticArmIk analytic_;  ///< closed-form IK of the grasp frame (used when options_.analyticIk and valid)
        ArmVector postureSeed_ = ArmVector::Zero();  ///< setIkPostureSeed()
        bool havePostureSeed_ = false;

        mutable std::mutex mutex_;  ///< protects grasps_, stats_, seedRng_
        mutable std::vector<Grasp> grasps_;
        mutable GraspGoalStatistics stats_;
        mutable ompl::RNG seedRng_;
        mutable std::atomic<bool> exhausted_{false};
        mutable std::atomic<bool> fallbackActive_{false};
        mutable std::atomic<bool> circleFallbackActive_{false};
        mutable long attemptsAtLastGrasp_ = 0;  ///< stats_.attempts when the last grasp was found (mutex_)
        /** passed-over pinches (mutex_), the best first, at most max(1, fallbackPinches) */
        mutable std::vector<PendingPinch> reserves_;
        mutable long passedOverCount_ = 0;      ///< passed-over grasps since clear() (mutex_)
        mutable std::atomic<unsigned long> generation_{1};  ///< incremented by clear(): per-thread caches reset
        detail::PerThread<ThreadData> data_;
    };
}  // namespace ompl_grasp

#endif
