/* ompl_grasp: replay of a timed pick-and-place in MuJoCo (the conveyor's physics check): the object may ride on a
   moving support (a belt), the arm follows its trajectory kinematically, the hand closes torque-limited and opens
   again, and the result says where the object came to rest. Units: m, s, rad; frame: the scene's world W. */
#ifndef OMPL_GRASP_VALIDITY_PHYSICS_REPLAY_H
#define OMPL_GRASP_VALIDITY_PHYSICS_REPLAY_H

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ompl_grasp/validity/PhysicsValidation.h"

namespace ompl_grasp
{
    /** \brief The script replayPickAndPlace() follows. Times are seconds from the start of the simulation. */
    struct PickPlaceScript
    {
        /** \brief Arm joint positions (rad) at time t in [0, duration] (imposed kinematically, as in
            validateGraspPhysics()). Must be continuous: the arm is driven by finite differences. */
        std::function<ArmVector(double)> arm;
        /** \brief Planned hand vector (model order) at time t: the servo reference before closeStart and after
            releaseEnd. */
        std::function<Eigen::VectorXd(double)> hand;
        /** \brief End of the script (s, > 0); the simulation runs settleTime longer with the arm where it ended. */
        double duration = 0.0;
        /** \brief The torque-limited close starts here (from hand(closeStart), toward closedHand, as in
            validateGraspPhysics()) and pushes on until releaseStart. */
        double closeStart = 0.0;
        /** \brief The planned closed hand: which side of the preshape each joint closes toward. */
        Eigen::VectorXd closedHand;
        /** \brief The hand opens between these times, linearly from where the close left it to hand(releaseEnd)
            (closeStart < releaseStart <= releaseEnd <= duration). */
        double releaseStart = 0.0, releaseEnd = 0.0;
        /** \brief s simulated after duration for the released object to come to rest (>= 0). */
        double settleTime = 1.5;
        /** \brief A scene object that moves rigidly at constant velocity (the belt): its id ("" for none) and
            velocity (m/s, world). It is driven kinematically; its geometry slides along the velocity and is reset
            by 2 mm steps, so a long belt stays where it is while its surface moves. */
        std::string movingSupport;
        Eigen::Vector3d supportVelocity = Eigen::Vector3d::Zero();
        /** \brief Initial velocity of the target (m/s, world; e.g. the belt's). */
        Eigen::Vector3d targetVelocity = Eigen::Vector3d::Zero();
        /** \brief Interval (s, > 0) of PickPlaceResult::trace. */
        double traceInterval = 0.05;
    };

    /** \brief What replayPickAndPlace() saw. */
    struct PickPlaceResult
    {
        /** \brief The object left its supports and rose with the hand by at least 1 cm (it was picked up). */
        bool lifted = false;
        /** \brief Where the object ended (world) and the scene object it rests on or in ("" when it touches none:
            still in the hand, or fallen below the scene). */
        Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
        std::string restingOn;
        /** \brief Its speed at the end was below 2 cm/s (it came to rest). */
        bool atRest = false;
        /** \brief The first scene object the object touched between the lift-off and the release, other than its
            supports ("" when none), and when (s). */
        std::string hitWhileHeld;
        double hitTime = 0.0;
        /** \brief The first robot link that touched a scene object after the close started, where it did not
            touch at the start of the close ("" when none), that object, and when (s). */
        std::string robotLink, robotObstacle;
        double robotHitTime = 0.0;
        /** \brief Largest displacement (m) of the object's origin and extreme points in the grasp frame between
            the lift-off and the release. */
        double drift = 0.0;
        /** \brief When (s) the drift first exceeded PhysicsOptions::maxDrift while held (the object slipped), or
            -1. */
        double slipTime = -1.0;
        /** \brief The simulation diverged or ran out of contact capacity (the run stopped; reason says when). */
        bool unstable = false;
        std::string reason;
        double simulatedTime = 0.0;
        /** \brief Hand links touching the object just before the release. */
        int handContacts = 0;
        /** \brief The object's pose every PickPlaceScript::traceInterval s from t = 0 (for animations). */
        std::vector<Eigen::Isometry3d> trace;
    };

    /** \brief Replay a pick-and-place in MuJoCo: the model of validateGraspPhysics() (the same robot, hand servos,
        contacts and options; \a target a free body of options.objectMass in the pose the scene gives it, no
        support pad), the arm following script.arm, the hand held at script.hand, then the torque-limited close,
        then opened, the moving support driven at its velocity. Deterministic; thread-safe like
        validateGraspPhysics().
        \throws ompl_grasp::Error for bad input, naming the field: script times out of order or not finite, no arm
        or hand function, a hand vector of the wrong size, an unknown target or moving support, bad options. */
    PickPlaceResult replayPickAndPlace(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const PickPlaceScript &script,
                                       const PhysicsOptions &options = {});
}  // namespace ompl_grasp

#endif
