/* ompl_grasp: immutable robot model (from URDF) and per-thread kinematics scratch data. */
#ifndef OMPL_GRASP_STATE_SPACES_ROBOT_MODEL_H
#define OMPL_GRASP_STATE_SPACES_ROBOT_MODEL_H

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ompl_grasp/state_spaces/HandDescription.h"
#include "ompl_grasp/state_spaces/ShapeSpec.h"

namespace ompl_grasp
{
    /** \brief Capacity of an arm vector: the most arm joints a model may have (7). A model with fewer
        (RobotModel::armDof(), 6 for a UR arm) uses the first armDof() entries; the others stay 0 (lower =
        upper = 0), so vector arithmetic on ArmVector ignores them. */
    constexpr int kArmDof = 7;
    /** \brief The fewest arm joints a model may have (a 6-D grasp pose needs 6). */
    constexpr int kMinArmDof = 6;

    using ArmVector = Eigen::Matrix<double, kArmDof, 1>;
    using Jacobian6 = Eigen::Matrix<double, 6, kArmDof>;
    using FrameIndex = int;

    /** \brief Load-time options: where the robot stands and how the hand is mounted. */
    struct RobotModelOptions
    {
        /** \brief Pose of the robot root link in the world, X_WB. */
        Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
        /** \brief Extra rotation (rad) about z of the fixed joint named handMountJoint. */
        double handYaw = 0.0;
        /** \brief The tool frame the planner and IK control (a link name). */
        std::string graspFrame = "grasp_frame";
        /** \brief Fixed joint whose origin receives handYaw with the built-in hand description (a hand file names
            its own `mount_joint`); empty: no hand mount yaw. */
        std::string handMountJoint = "bh_mount_joint";
        /** \brief Without a mount joint, links whose names start with this prefix belong to the hand. */
        std::string handLinkPrefix = "bh_";
        /** \brief Hand description file (docs/ROBOT.md). Empty: fromUrdfFile() reads `<urdf without .urdf>.hand.yaml`
            beside the URDF when it exists; otherwise (and for fromUrdfString()) the built-in BH8-280 description. */
        std::string handFile;
        /** \brief Directories that `package://NAME/...` mesh names are resolved in (NAME/... below each, or ... when
            the directory itself is named NAME), before those of the OMPL_GRASP_PACKAGE_PATH environment variable
            (colon-separated). Relative mesh names are resolved against the URDF's directory. */
        std::vector<std::string> packagePath;
        /** \brief A hand description given in code; takes precedence over handFile. */
        std::optional<HandDescription> hand;
    };

    /** \brief Robot base pose in the world from (x, y, z, yaw): metres and rad about world z. */
    Eigen::Isometry3d basePose(double x, double y, double z, double yaw);

    /** \brief One collision element of a link, in the link frame L: a primitive, or a mesh file (URDF `<mesh>`). */
    struct LinkCollision
    {
        ShapeSpec shape;  ///< the primitive (a mesh: unused, a unit box)
        Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
        /** \brief Resolved path of a mesh (OBJ, STL, DAE, ... ; empty for a primitive) and its `scale`. The model
            does not read it: the validity layer loads it and collides with its convex hull (resolvedCollisions()). */
        std::string meshFile;
        Eigen::Vector3d meshScale = Eigen::Vector3d::Ones();
    };

    struct RobotLink
    {
        std::string name;
        int parentJoint = -1;  ///< index into joints(), -1 for the root
        bool isHand = false;
        std::vector<LinkCollision> collisions;
    };

    enum class JointType
    {
        Fixed,
        Revolute,
        Continuous,
        Prismatic  ///< hand joints only (e.g. parallel-jaw fingers); value in m along the axis
    };

    struct RobotJoint
    {
        std::string name;
        JointType type = JointType::Fixed;
        int parentLink = -1;
        int childLink = -1;
        Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< origin: child joint frame in the parent link
        Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();          ///< unit axis in the joint frame
        double lower = 0.0, upper = 0.0;                          ///< rad (prismatic: m)
        double velocity = 0.0;                                    ///< rad/s
        double effort = 0.0;
        /** \brief Where the value lives: arm joints 0..6 in the arm vector; hand joints index the hand
            vector; -1 for fixed joints. */
        int index = -1;
        bool isArm = false;
        /** \brief For mimic joints: the hand-vector index of the mimicked joint, else -1. value =
            multiplier * that + offset. */
        int mimicIndex = -1;
        double mimicMultiplier = 1.0, mimicOffset = 0.0;
        /** \brief Internal fast path: +-3 for +-z, +-2 for +-y, 0 for a general axis. */
        int axisKind = 0;
    };

    /** \brief Immutable kinematic and geometric model of an arm with a hand, built from URDF.

        Configuration layout: the arm vector (armDof() values, chain order root -> grasp frame, unused entries up
        to kArmDof 0) and the
        hand vector (one value per movable non-arm joint, sorted by joint name, including mimic joints so that
        the hand closing simulation can move coupled joints independently; applyMimic() fills them
        from their leaders). Links are stored parents before children. Share it across threads as
        `std::shared_ptr<const RobotModel>`; all mutable scratch lives in RobotData. */
    class RobotModel
    {
    public:
        /** \brief Parse a URDF file. Throws ompl_grasp::Error naming the file on a missing file,
            malformed XML, or a URDF without the expected chain (kMinArmDof to kArmDof movable joints from the root
            to options.graspFrame). */
        static std::shared_ptr<const RobotModel> fromUrdfFile(const std::string &path,
                                                              const RobotModelOptions &options = {});
        static std::shared_ptr<const RobotModel> fromUrdfString(const std::string &xml,
                                                                const RobotModelOptions &options = {},
                                                                const std::string &sourceName = "<string>");

        const std::string &name() const
        {
            return name_;
        }
        const std::string &source() const
        {
            return source_;
        }
        const RobotModelOptions &options() const
        {
            return options_;
        }
        const std::vector<RobotLink> &links() const
        {
            return links_;
        }
        const std::vector<RobotJoint> &joints() const
        {
            return joints_;
        }
        /** \brief Link index by name, -1 if unknown. */
        int linkIndex(const std::string &name) const;
        /** \brief Link index by name; throws Error naming the known links if unknown. */
        int requireLink(const std::string &name) const;

        /** \brief The hand description, resolved against this model (ids filled in). */
        const HandDescription &hand() const
        {
            return hand_;
        }

        /** \brief Joint indices (into joints()) of the arm joints, in arm-vector order. */
        const std::vector<int> &armJoints() const
        {
            return armJoints_;
        }
        /** \brief Joint indices (into joints()) of the hand joints, in hand-vector order. */
        const std::vector<int> &handJoints() const
        {
            return handJoints_;
        }
        int handDof() const
        {
            return static_cast<int>(handJoints_.size());
        }
        const std::vector<std::string> &armJointNames() const
        {
            return armJointNames_;
        }
        /** \brief Number of arm joints (kMinArmDof .. kArmDof): the planning space's dimension. */
        int armDof() const
        {
            return static_cast<int>(armJoints_.size());
        }
        const ArmVector &armLower() const
        {
            return armLower_;
        }
        const ArmVector &armUpper() const
        {
            return armUpper_;
        }
        const ArmVector &armVelocity() const
        {
            return armVelocity_;
        }
        /** \brief Hand joint index (into the hand vector) by joint name, -1 if unknown. */
        int handJointIndex(const std::string &jointName) const;

        /** \brief The controlled tool frame (link index). */
        FrameIndex graspFrame() const
        {
            return graspFrame_;
        }
        /** \brief Pose of the root link in the world (X_WB). */
        const Eigen::Isometry3d &basePose() const
        {
            return options_.X_WB;
        }

        /** \brief Sets every mimic joint of \a qHand from its leader (value = m * leader + offset). */
        void applyMimic(Eigen::VectorXd &qHand) const;
        /** \brief The "open" hand the arm travels with: finger joints at the limit they close away from
            (HandDescription closeDirection) moved inward by HandDescription::maxOpening (times each joint's coupling
            ratio), other hand joints at max(lower, 0) clamped into their limits, mimic applied. */
        Eigen::VectorXd openHand() const;
        /** \brief True when q is inside the arm limits (inclusive) and finite. */
        bool withinArmLimits(const ArmVector &q) const;

        /** \brief A short human summary (links, joints, limits, frames). */
        std::string summary() const;

    private:
        RobotModel() = default;
        void finalize();
        /** \brief Resolves and checks hand_'s names against the links and joints (errors name the hand file). */
        void resolveHand(const std::map<std::string, int> &jointByName, bool fromFile);

        std::string name_;
        std::string source_;
        RobotModelOptions options_;
        std::vector<RobotLink> links_;
        std::vector<RobotJoint> joints_;
        std::vector<int> armJoints_;
        std::vector<int> handJoints_;
        std::vector<std::string> armJointNames_;
        ArmVector armLower_, armUpper_, armVelocity_;
        FrameIndex graspFrame_ = -1;
        HandDescription hand_;
    };

    using RobotModelPtr = std::shared_ptr<const RobotModel>;

    /** \brief Per-thread kinematics scratch for one RobotModel (Pinocchio-style Data). Sized once in
        the constructor; the algorithms below never allocate. */
    class RobotData
    {
    public:
        explicit RobotData(const RobotModel &model);

        /** \brief World pose of every link, X_WL, after forwardKinematics (index = link index). */
        std::vector<Eigen::Isometry3d> X_WL;
        /** \brief The last configuration written by forwardKinematics. */
        ArmVector qArm;
        Eigen::VectorXd qHand;
    };

    /** \brief Forward kinematics of every link: fills data.X_WL from the arm vector and the hand
        vector (size model.handDof(); mimic joints are taken as given, call applyMimic first if wanted). */
    void forwardKinematics(const RobotModel &model, RobotData &data, const ArmVector &qArm,
                           const Eigen::VectorXd &qHand);
    /** \brief Forward kinematics of the arm chain only (links up to the grasp frame and the links whose
        poses depend only on the arm); hand links keep stale poses. Cheaper, for IK. */
    void armForwardKinematics(const RobotModel &model, RobotData &data, const ArmVector &qArm);

    /** \brief Transform from a joint's parent link to its child link at joint value \a q (rad):
        X_PJ * R(axis, q); q is ignored for fixed joints. */
    Eigen::Isometry3d jointTransform(const RobotJoint &joint, double q);

    /** \brief Pose of a frame (link) after forwardKinematics / armForwardKinematics. */
    inline const Eigen::Isometry3d &framePose(const RobotData &data, FrameIndex frame)
    {
        return data.X_WL[frame];
    }

    /** \brief Geometric Jacobian (6 x kArmDof) of \a frame's origin, world-aligned: rows 0-2 linear
        velocity (m/rad), rows 3-5 angular velocity. Precondition: forward kinematics was run with the
        current arm vector; \a frame must be on the arm chain or rigidly attached after it. */
    void computeFrameJacobian(const RobotModel &model, const RobotData &data, FrameIndex frame, Jacobian6 &J);

    /** \brief Pose error (6-vector) between a current and desired pose, world-aligned: position
        difference p_des - p_cur (m), then the rotation vector of R_des R_cur^T (rad). */
    Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d &current, const Eigen::Isometry3d &desired);

    /** \brief The one pose distance used for approach and goal tests: |dp| + w |dtheta| with
        w = rotationWeight metres per radian (default 0.05: 10 deg ~ 8.7 mm). */
    double poseDistance(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, double rotationWeight = 0.05);
}  // namespace ompl_grasp

#endif
