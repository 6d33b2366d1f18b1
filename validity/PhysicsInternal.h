/* ompl_grasp (private to ompl_grasp_physics): the pieces validateGraspPhysics() is made of. PhysicsModel.cpp writes
   and compiles the MuJoCo model, PhysicsMotion.cpp plans the kinematic script (the approach, the replay of the
   post-grasp motion and a shake that fits the scene), PhysicsValidation.cpp simulates it and gives the verdict. */
#ifndef OMPL_GRASP_VALIDITY_PHYSICS_INTERNAL_H
#define OMPL_GRASP_VALIDITY_PHYSICS_INTERNAL_H

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/validity/AttachedObject.h"
#include "ompl_grasp/validity/PhysicsValidation.h"

namespace ompl_grasp
{
    namespace physics_detail
    {
        // ---- model (PhysicsModel.cpp) ----

        // Hand servos: force = clamp(kp (q_ref - q) + kv (v_ref - v), +-limit). Stiff, so that the fingers close at
        // the commanded speed until they meet resistance (the BH's worm drives are not backdrivable), then push
        // with the stall torque. zeta = kv / (2 sqrt(kp I)) ~ 0.5 with the finger armature I = 0.01 kg m^2.
        constexpr double kHandKp = 100.0;  // N m / rad
        constexpr double kHandKv = 1.0;    // N m s / rad
        // Prismatic fingers (parallel jaws): the same kv / kp ratio, stiff enough that 1 mm of servo error is 5 N. Their
        // kv is joint damping, which MuJoCo's Euler step integrates implicitly: as the actuator's explicit velocity
        // term it made light fingers on a light wrist oscillate (stable only for dt kv / m < 2, m ~ 0.03-0.06 kg).
        constexpr double kSlideKp = 5000.0;  // N / m
        constexpr double kSlideKv = 50.0;    // N s / m

        /** Servo gain of hand joint \a j (kHandKp or kSlideKp). */
        inline double handKp(const RobotJoint &j)
        {
            return j.type == JointType::Prismatic ? kSlideKp : kHandKp;
        }
        inline double handKv(const RobotJoint &j)
        {
            return j.type == JointType::Prismatic ? kSlideKv : kHandKv;
        }
        /** Force (N) or torque (N m) limit of a driven finger joint: the hand description's maximum finger force for
            a prismatic joint, \a fingerTorque for a revolute one. */
        inline double fingerLimit(const RobotModel &model, const RobotJoint &j, double fingerTorque)
        {
            return j.type == JointType::Prismatic ? model.hand().maxFingerForce : fingerTorque;
        }
        /** Closing speed of a driven finger joint: the hand description's close_speed (m/s) for a prismatic joint,
            \a closeSpeed (rad/s) for a revolute one. */
        inline double fingerSpeed(const RobotModel &model, const RobotJoint &j, double closeSpeed)
        {
            return j.type == JointType::Prismatic ? model.hand().closeSpeed : closeSpeed;
        }

        /** Roles of the hand-vector entries in the simulated close. */
        enum class HandRole
        {
            Held,      // spread and other joints held at the preshape
            Proximal,  // driven toward closed, torque limited
            Distal     // follows its proximal's mimic coupling until breakaway
        };

        struct HandLayout
        {
            std::vector<HandRole> role;   // per hand-vector index
            std::vector<int> proximalOf;  // for distal entries: the proximal's hand index, else -1
            std::vector<int> distalOf;    // for proximal entries: the distal's hand index, else -1
        };

        /** Barrett: a mimic joint whose leader is the joint right before it in the chain is a coupled distal. Other
            hand families: every finger's first joint is driven (Proximal), the rest held. */
        HandLayout handLayout(const RobotModel &model);

        /** MJCF names of the robot's joints and links ("joint:<name>", "link:<name>"). */
        std::string jointName(const RobotJoint &j);
        std::string linkName(const RobotLink &l);
        /** MJCF name of static geom \a p of scene object \a i ("static:<i>:<id>:<p>"). */
        std::string staticGeomName(std::size_t i, const SceneObject &object, std::size_t p);
        /** Names of the static geom of mesh (plane) k of scene object i. */
        std::string staticMeshGeomName(std::size_t i, const SceneObject &object, std::size_t k);
        std::string staticPlaneGeomName(std::size_t i, const SceneObject &object, std::size_t k);

        /** A static box under a target that floats above its support (scenes are not always exact), so that the
            simulated object stays where the grasp was planned instead of dropping. */
        struct SupportPad
        {
            bool present = false;
            std::size_t object = 0;  // the static object below (the pad counts as part of it)
            Eigen::Vector3d centre = Eigen::Vector3d::Zero();
            Eigen::Vector3d halfSize = Eigen::Vector3d::Zero();
            std::string geomName;  // "pad:<object index>:<id>"
        };

        /** The pad under objects[targetIndex]: present when the target's lowest point (world bounding box) is
            1 mm to 5 cm above the highest top of the static objects whose bounding boxes lie under its footprint;
            it fills that gap over the footprint. */
        SupportPad supportPad(const std::vector<SceneObject> &objects, std::size_t targetIndex);

        /** The frame O of a target: its first primitive's pose, or its first mesh's frame (mesh targets). */
        Eigen::Isometry3d targetFrame(const SceneObject &target);

        /** The target's points that bound it, in its frame O: the half extents of each primitive, or the corners of
            each mesh's bounding box. */
        std::vector<Eigen::Vector3d> targetExtremePoints(const SceneObject &target);

        /** Throws Error naming the field (validateGraspPhysics: options.<field> must be ...). */
        void validateOptions(const PhysicsOptions &options);

        /** The target among \a objects (its index in \a index); throws Error listing the known ids if unknown or
            when it has no primitives. */
        const SceneObject &findTarget(const std::vector<SceneObject> &objects, const std::string &target,
                                      std::size_t &index);

        /** What replayPickAndPlace() changes in the model: one scene object moves (a belt: its geoms on a body
            with a slide joint "kinematic_slide" along \a kinematicAxis, driven kinematically), and no support pad
            (the target rides on that object). */
        struct ModelExtras
        {
            std::string kinematicObject;  // scene id, "" for none
            Eigen::Vector3d kinematicAxis = Eigen::Vector3d::UnitX();  // world, unit
            bool supportPad = true;
        };

        /** MJCF name of the body of the kinematic object. */
        std::string kinematicBodyName(const std::string &id);

        /** The MJCF text of the model (validates options, target and shapes first). */
        std::string buildXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                             const std::string &target, const PhysicsOptions &options,
                             const ModelExtras &extras = ModelExtras());

        struct ModelDeleter
        {
            void operator()(mjModel *m) const
            {
                mj_deleteModel(m);
            }
        };
        struct DataDeleter
        {
            void operator()(mjData *d) const
            {
                mj_deleteData(d);
            }
        };
        using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
        using DataPtr = std::unique_ptr<mjData, DataDeleter>;

        /** Compile MJCF text (serialised: MuJoCo 2.x's parser has global state). Throws Error with MuJoCo's
            message when it rejects the model. */
        ModelPtr compileXml(const std::string &xml);

        /** Throws std::logic_error when the generated model lacks \a name (a bug, not bad input). */
        int requireId(const mjModel *m, int type, const std::string &name);
        /** World pose of MuJoCo body \a body (after mj_forward / mj_step1). */
        Eigen::Isometry3d bodyPose(const mjData *d, int body);

        /** Where the robot and the scene are in a compiled model. */
        struct ModelIndex
        {
            std::vector<int> armQ, armV;        // qpos / dof address per arm joint
            std::vector<int> bodyLink;          // MuJoCo body -> robot link (-1: not a robot body)
            std::vector<char> handBody;         // MuJoCo body -> 1 for a hand link
            std::map<int, std::string> owner;   // geom of a scene object other than the target -> its id
        };
        /** "" when the last step was sound, else what went wrong: "simulation became unstable" (bad accelerations,
            velocities or positions) or "simulation ran out of contact / constraint capacity". */
        std::string stepTrouble(const mjData *d);

        /** Raise free body \a body's joint \a freeJoint out of any initial penetration of the bodies \a
            isSupport accepts (at most three passes of mj_forward). */
        void liftOutOfPenetration(const mjModel *m, mjData *d, int body, int freeJoint,
                                  const std::function<bool(int)> &isSupport);

        ModelIndex indexModel(const RobotModel &model, const mjModel *m, const std::vector<SceneObject> &objects,
                              std::size_t targetIndex);

        // ---- hand servos (PhysicsHand.cpp) ----

        /** The simulated hand: PD servos on every hand joint and the torque-limited close (proximal joints ramp
            toward their closing limit at the closing speed, clamped to the finger force; a Barrett distal follows
            its proximal's mimic coupling until the proximal stalls, then closes on its own: the TorqueSwitch
            breakaway). One per simulation; prepareClose() before close(). */
        class HandDriver
        {
        public:
            HandDriver(const RobotModel &model, const mjModel *m, const PhysicsOptions &options);

            /** Close from \a preshape toward \a closedHand (its side of the preshape sets each joint's direction,
                the URDF limit on that side the target); resets the breakaway state. */
            void prepareClose(const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand);
            /** s the slowest driven finger needs from the preshape to its closing limit (distal included). */
            double travelTime() const;
            /** A finger cannot be pushed open past its preshape (the BH8-280's worm drives are not backdrivable):
                the joint ranges of the driven fingers start there. restoreRanges() undoes it (to open the hand). */
            void limitOpening(mjModel *m);
            void restoreRanges(mjModel *m) const;

            /** Servo hand joint \a h to position \a ref (rad or m) with velocity feed-forward \a vref. */
            void servo(mjData *d, int h, double ref, double vref) const;
            /** Every hand joint to \a ref (hand vector, model order), at rest. */
            void hold(mjData *d, const Eigen::VectorXd &ref) const;
            /** One control step of the close at time \a t (s), \a tc s after it started (tc < 0: the hand is held
                at the preshape). */
            void close(mjModel *m, mjData *d, double t, double tc);
            /** The simulated hand vector. */
            Eigen::VectorXd position(const mjData *d) const;

            int qAddress(int h) const
            {
                return handQ_[h];
            }
            int actuator(int h) const
            {
                return handAct_[h];
            }

        private:
            const RobotModel &model_;
            PhysicsOptions options_;
            HandLayout layout_;
            int nh_ = 0;
            std::vector<int> handQ_, handV_, handAct_, handJnt_;
            Eigen::VectorXd preshape_, closedHand_;
            std::vector<double> closeDir_, closeLimit_;
            double syncTime_ = 0.0;
            std::vector<char> brokenAway_;
            std::vector<double> distalStart_, distalStartTime_, distalRef_, lockRef_;
            std::vector<double> savedRange_, savedForceRange_;
            bool ratchet_ = false;  // PhysicsOptions::nonBackdrivableFingers on a Barrett-family hand
        };

        // ---- kinematic script (PhysicsMotion.cpp) ----

        /** Quintic smoothstep on [0, 1] (zero velocity and acceleration at both ends). */
        double smooth(double s);

        /** A joint-space polyline parameterised by a scalar u (m of grasp-frame travel; ascending): at()
            interpolates linearly between waypoints and clamps to the ends. */
        struct LinePath
        {
            std::vector<double> u;
            std::vector<ArmVector> q;
            ArmVector at(double v) const;
        };

        /** IK waypoints (about 2 mm apart) of X_WG0 translated by origin + u dir for u in [uMin, uMax]
            (uMin <= 0 <= uMax), each seeded by its neighbour, outward from u = 0 where the arm is at q0. False
            (with \a reason "<what> out of reach: ...") when IK fails or jumps to another branch. */
        bool buildLine(const RobotModel &model, RobotData &data, ompl::RNG &rng, const ArmVector &q0,
                       const Eigen::Isometry3d &X_WG0, const Eigen::Vector3d &origin, const Eigen::Vector3d &dir,
                       double uMin, double uMax, const char *what, LinePath &path, std::string &reason);

        /** One rest-to-rest piece of the arm script after the close: path.at(length * smooth(tau / duration)). */
        struct ScriptRun
        {
            std::string name;  // phase name for the reasons ("lift", "retreat", "raise")
            LinePath path;     // u from 0 to length
            double length = 0.0;
            double duration = 0.0;  // s
        };

        /** The replayed post-grasp motion: \a segments split at corners (grasp-frame direction turning by more
            than 30 deg), each run timed by PhysicsOptions::postGraspSpeed / postGraspAcceleration. Validates
            the segments (finite, within limits, contiguous from \a grasp; Error naming motion.postGrasp[k]). */
        std::vector<ScriptRun> replayRuns(const RobotModel &model, RobotData &data, const ArmVector &grasp,
                                          const std::vector<PhysicsSegment> &segments, const PhysicsOptions &options);

        /** The shake chosen by chooseShake(). */
        struct ShakePlan
        {
            Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // world, unit; zero when there is no shake
            double amplitude = 0.0;                           // m
            double frequency = 0.0;                           // Hz
            double centre = 0.0;         // m along the axis: the shake is about path.at(centre)
            double shiftDuration = 0.0;  // s of the rest-to-rest move to the centre before the shake (0: none)
            LinePath path;               // u in [centre - amplitude, centre + amplitude] (at least)
            std::string note;                                 // "" for the configured shake, else what changed
            std::string failure;                              // only with adaptShake = false: IK failed
        };

        /** The scenes the shake is checked against, with the target attached to the grasp frame: as it is
            (\a tight: the line must not pass through a collision) and with the other objects grown by
            PhysicsOptions::shakeClearance (\a padded: the shake must keep that margin). */
        struct ShakeScenes
        {
            CollisionScenePtr tight, padded;
            AttachedObject tightHeld, paddedHeld;
        };

        /** The shake about arm configuration \a qTop (the end of the post-grasp motion). With
            options.adaptShake and \a scenes: the configured axis, then world z, x, y, each walked by IK to
            amplitude + shakeClearance on both sides (up to twice that when it does not fit), stopping at IK
            failures and real collisions; the first axis where the full amplitude fits in the waypoints free in
            the grown scene (about qTop, else as near it as the longest free run allows), else the one with the
            largest free amplitude (the frequency raised by sqrt(amplitude / reduced), at most 2x, to keep the
            peak acceleration), else none (amplitude 0). Without them: the configured shake, unchecked (failure
            set when IK fails). */
        ShakePlan chooseShake(const RobotModel &model, RobotData &data, ompl::RNG &rng, const ArmVector &qTop,
                              const ShakeScenes *scenes, const Eigen::VectorXd &closedHand,
                              const PhysicsOptions &options);
    }  // namespace physics_detail
}  // namespace ompl_grasp

#endif
