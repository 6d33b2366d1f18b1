/* ompl_grasp: force-closure scoring as a goal validity checker. */
#ifndef OMPL_GRASP_VALIDITY_GRASP_VALIDITY_CHECKER_H
#define OMPL_GRASP_VALIDITY_GRASP_VALIDITY_CHECKER_H

#include <string>
#include <vector>

#include <ompl/util/ClassForward.h>

#include "ompl_grasp/detail/PerThread.h"
#include "ompl_grasp/validity/HandModel.h"
#include "ompl_grasp/validity/GraspScorer.h"

namespace ompl_grasp
{
    /** \brief Acceptance rules of GraspValidityChecker. */
    struct GraspValidityOptions
    {
        int minContacts = 3;                ///< at least this many hand links touch the target
        /** \brief Finger opening (rad, >= 0) of the preshapes beyond the travel hand (createHandModel(); barrett
            only). GraspGoalRegion sets it from the target's size (GraspGoalOptions::fingerOpening). */
        double fingerOpening = 0.0;
        double minScore = 0.0;              ///< the scorer's value must be > minScore (strictly)
        /** \brief rank(G) = 6 and LP2 d* > 0 (frictional form closure with soft fingers) must hold. */
        bool requireForceClosure = true;
        /** \brief Run LP3 with the BarrettHand contact Jacobian (3 finger motors) and report its d* (one more
            LP per grasp; off by default since acceptance does not need it unless requireInternalForceControl). */
        bool useHandJacobian = false;
        /** \brief Also require the seed's LP3 condition (d* = 0: no internal force the motors cannot
            control). Off by default: with 3 finger motors and n_c soft contacts dim N(G) = 4 n_c - 6 > 3
            whenever n_c >= 3, so N(G) and N(J^T) always intersect and LP3 typically finds a compressive
            internal force; requiring it rejects nearly every multi-contact (enveloping) grasp of this
            underactuated hand. */
        bool requireInternalForceControl = false;
        /** \brief Friction safety factor k (>= 1; 1 disables): with requireForceClosure, frictional form closure
            must also hold with every contact's mu divided by k, so that grasps closing only with nearly all the
            friction (fingertips on a slanted side) are rejected. 1.25: mu 0.5 -> 0.4; 1.5 would reject every grasp
            of the bundled cone (its 18.4 deg side needs mu >= 0.33). */
        double frictionSafetyFactor = 1.25;
        /** \brief Grasps with fewer contacts than this (pinches) must also pass squeezeBalance() (0 disables;
            squeezeHolds(), or evaluate() when asked: GraspGoalRegion asks): each finger contact pressing with
            [fingerForce, forceRatio fingerForce], the palm passive, mu / frictionSafetyFactor, must hold the weight
            under +-squeeze.acceleration (gravity along world -z). Force closure lets a contact carry any small
            force, but every BarrettHand finger squeezes: a ball pinched above its equator is pushed out. 4: the
            goal region's preferredMinContacts (docs/BENCHMARKS.md "Figures behind option defaults"). */
        int squeezeCheckBelowContacts = 4;
        /** \brief Load and squeeze of the squeezeBalance() test (center and frictionSafetyFactor are filled in per
            grasp from the checker's centre and frictionSafetyFactor). Defaults: 0.3 kg (the physics check's object),
            2 m/s^2 (the +-0.05 m, 1 Hz shake: 0.05 (2 pi)^2 = 1.97 m/s^2), fingerForce 5 N, forceRatio 2. */
        SqueezeBalanceOptions squeeze;
        bool rejectObstacleContact = true;  ///< reject grasps where a finger stopped at an obstacle
        ForceClosureOptions forceClosure;   ///< center / torqueScale / handJacobian are filled in per grasp
        HandCloseOptions hand;
    };

    /** \brief Everything known about one evaluated grasp. */
    struct GraspEvaluation
    {
        bool accepted = false;
        double score = 0.0;
        bool forceClosure = false;      ///< the closure test that acceptance used (see GraspValidityOptions)
        int rankG = 0;
        double formClosureMargin = 0.0;
        double internalForceMargin = 0.0;
        std::vector<Contact> contacts;  ///< world frame
        Eigen::VectorXd qHand;          ///< hand vector after closing
        double spread = 0.0;            ///< preshape used
        bool obstacleHit = false;
        std::string reason;             ///< why it was rejected ("" when accepted)
        double closeSeconds = 0.0;      ///< time in hand closing
        double scoreSeconds = 0.0;      ///< time in force-closure test + scorer
    };

    OMPL_CLASS_FORWARD(GraspValidityChecker);

    /** \brief Decides whether an arm state with a hand preshape is a grasp of the target: closes the
        BarrettHand, requires >= minContacts contacts, force closure (rank(G) = 6, LP2 d* > 0, LP3 with the
        hand Jacobian) and score > minScore. This is what the goal region and the planners call
        ("force-closure scoring plugged in as a goal validity checker"). Thread-safe: evaluate() uses
        per-thread scratch. */
    class GraspValidityChecker
    {
    public:
        /** \param center_W object centre of mass in the world (torque reference), \param torqueScale the
            object's characteristic length (m). */
        GraspValidityChecker(CollisionScenePtr scene, const std::string &target, GraspScorerPtr scorer,
                             const Eigen::Vector3d &center_W, double torqueScale, GraspValidityOptions options = {});

        /** \brief Evaluate the grasp at arm state \a qArm with preshape \a spread (rad). Never throws for
            geometry; returns out.accepted. With \a squeezeTest, squeezeHolds() is applied too, after the
            force-closure tests and before the score: a pinch that fails it is not scored (reason "the fingers'
            squeeze cannot hold the object's weight (squeezeBalance)"). */
        bool evaluate(const ArmVector &qArm, double spread, GraspEvaluation &out, bool squeezeTest = false) const;

        /** \brief The squeeze test of GraspValidityOptions::squeezeCheckBelowContacts for the contacts of an
            evaluated grasp: true when there are at least that many contacts (or the test is off), else
            squeezeBalance() with the checker's centre and frictionSafetyFactor. Not part of evaluate():
            GraspGoalRegion applies it to the grasps it samples, while GraspRRT's approach grasps are accepted by
            force closure and quality as in Vahrenkamp et al. 2010. Thread-safe. */
        bool squeezeHolds(const std::vector<Contact> &contacts) const;

        /** \brief The closing model of the robot's hand (createHandModel()). */
        const HandModel &hand() const
        {
            return *hand_;
        }
        const GraspScorerPtr &scorer() const
        {
            return scorer_;
        }
        const GraspValidityOptions &options() const
        {
            return options_;
        }
        const std::string &target() const
        {
            return target_;
        }
        const Eigen::Vector3d &center() const
        {
            return center_;
        }
        double torqueScale() const
        {
            return torqueScale_;
        }

    private:
        CollisionScenePtr scene_;
        std::string target_;
        HandModelPtr hand_;
        GraspScorerPtr scorer_;
        Eigen::Vector3d center_;
        double torqueScale_;
        GraspValidityOptions options_;
        detail::PerThread<HandCloseData> data_;
    };
}  // namespace ompl_grasp

#endif
