/* ompl_grasp: a world of obstacles (primitives, triangle meshes, planes) loaded from MoveIt PlanningScene YAML. */
#ifndef OMPL_GRASP_VALIDITY_SCENE_H
#define OMPL_GRASP_VALIDITY_SCENE_H

#include <memory>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/Shape.h"

namespace ompl_grasp
{
    /** \brief One primitive of a scene object: its shape in its own frame S (see ShapeType) and the pose
        X_WS of S in the world W (the scene file's frame `base_link`). Units: m. */
    struct ScenePrimitive
    {
        ShapeSpec shape;
        Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
    };

    /** \brief One triangle mesh of a scene object: the (welded, checked, scaled) mesh in its own frame M, shared
        and immutable, and the pose X_WM of M in the world W. Units: m. */
    struct SceneMesh
    {
        std::shared_ptr<const TriangleMesh> mesh;
        Eigen::Isometry3d X_WM = Eigen::Isometry3d::Identity();
        std::string sourceFile;            ///< the mesh_file as resolved (absolute or relative to the cwd); empty inline
        Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< the scale applied to the file's vertices
        /** \brief The mesh is a convex hull (a points_file's): CollisionScene gives it the exact fcl::Convex of a
            convex polyhedron, whose queries are cheaper than a triangle BVH's. */
        bool convexHull = false;
    };

    /** \brief One plane of a scene object, MoveIt's shape_msgs/Plane a x + b y + c z + d = 0 in its frame P, taken
        as the solid half-space a x + b y + c z + d <= 0 (FCL's Halfspace convention, n.x <= -d with n = (a, b, c)):
        the normal (a, b, c) points out of the solid, so a floor is coef [0, 0, 1, 0]. \a coef is normalised to a
        unit normal by the loader. */
    struct ScenePlane
    {
        Eigen::Vector4d coef = Eigen::Vector4d(0.0, 0.0, 1.0, 0.0);
        Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
    };

    /** \brief A named collision object made of primitives, meshes and planes (at least one of them; they may
        overlap each other and other objects; only contacts of the robot count as collisions). */
    struct SceneObject
    {
        std::string id;
        std::vector<ScenePrimitive> primitives;
        std::vector<SceneMesh> meshes;
        std::vector<ScenePlane> planes;

        /** \brief True when the object has meshes or planes. */
        bool hasMeshesOrPlanes() const
        {
            return !meshes.empty() || !planes.empty();
        }
    };

    /** \brief Pose of the robot base B in the world W on a floor-parallel mount: translation (x, y, z) in m
        and a rotation by \a yaw (rad) about the world z axis. z > 0 means the base stands on an implicit
        pedestal that is not part of the scene. */
    struct BasePose
    {
        double x = 0.0;
        double y = 0.0;
        double z = 0.0;
        double yaw = 0.0;

        /** \brief X_WB = Translation(x, y, z) * RotZ(yaw). */
        Eigen::Isometry3d toIsometry() const;
    };

    /** \brief A scene: obstacles in the world frame W plus the optional `ompl_grasp:` problem block.

        All poses are in W, which is the frame `base_link` of the file. The robot base is NOT at W: its pose
        X_WB is \a basePose (absent means the caller must choose one). Values are as loaded; the loader has
        already checked that \a target names an object and that \a start has 6 or 7 finite values (it does not
        know the robot, so joint limits are not checked here). */
    /** \brief Where one robot (by its URDF `<robot name>`) stands in a scene: `ompl_grasp: robots: NAME: {...}`. */
    struct RobotPlacement
    {
        std::optional<BasePose> basePose;
        std::optional<double> handYaw;
        std::optional<std::vector<double>> start;  ///< one value per arm joint (6 or 7, rad)
    };

    /** \brief Largest target speed (m/s) a scene, GraspProblem::Config::targetVelocity or --target-velocity may give:
        a conveyor faster than this leaves the WAM's workspace (about 1 m across) in under half a second. */
    constexpr double kMaxTargetSpeed = 2.0;

    /** \brief Throws ompl_grasp::Error "<context>: ..." unless \a v (m/s, world frame) has finite components and
        |v| <= kMaxTargetSpeed. */
    void validateTargetVelocity(const Eigen::Vector3d &v, const std::string &context);

    /** \brief A conveyor belt (`ompl_grasp: conveyor: {belt: ID, direction: [dx, dy, dz], entry: [x, y, z]}`, used by
        ompl_grasp_conveyor): objects ride on the top of object \a belt in \a direction, entering with the centre of
        their bottom at \a entry. World frame W, m. */
    struct ConveyorSpec
    {
        std::string belt;                                      ///< id of the belt object (an object of the scene)
        Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit vector, the way the belt moves
        Eigen::Vector3d entry = Eigen::Vector3d::Zero();       ///< m, where objects enter (bottom centre)
    };

    struct Scene
    {
        std::string source = "<string>";            ///< file path, or the name given to parseScene()
        std::vector<SceneObject> objects;            ///< in file order; ids are unique
        std::optional<BasePose> basePose;            ///< robot base pose X_WB (m, rad)
        std::optional<double> handYaw;               ///< hand mount yaw about the flange z axis (rad)
        std::optional<std::string> target;           ///< id of the object to grasp
        std::optional<std::vector<double>> start;    ///< start arm configuration (rad, 6 or 7 values: one per arm joint)
        /** \brief Per-robot placements (`ompl_grasp: robots:`), by URDF robot name; they take precedence over
            basePose / handYaw / start for that robot (GraspProblem). */
        std::map<std::string, RobotPlacement> robots;
        /** \brief The target's constant linear velocity (m/s, world frame W) from `ompl_grasp: target_motion:
            {linear_velocity: [vx, vy, vz]}`; absent: the target is static. Finite, |v| <= kMaxTargetSpeed. */
        std::optional<Eigen::Vector3d> targetVelocity;
        /** \brief The conveyor of `ompl_grasp: conveyor:`; absent: the scene has none. */
        std::optional<ConveyorSpec> conveyor;

        /** \brief The object named \a id, or nullptr if there is none. */
        const SceneObject *findObject(const std::string &id) const;

        /** \brief The object named \a id; throws ompl_grasp::Error
            "scene <source>: unknown object id 'X' (known: a, b, c)" if there is none. */
        const SceneObject &object(const std::string &id) const;
    };

    /** \brief Load a scene from a MoveIt PlanningScene YAML file (format: scenes/README.md).

        Throws ompl_grasp::Error naming the file (and the field path, e.g.
        "world.collision_objects[2].primitives[0].dimensions") for a missing/unreadable file, malformed
        YAML and every invalid value. Quaternions within 1e-3 of unit norm are normalised. */
    Scene loadScene(const std::string &path);

    /** \brief Parse a scene from YAML text; \a sourceName prefixes error messages and becomes Scene::source.
        Same rules and errors as loadScene(). */
    Scene parseScene(const std::string &yamlText, const std::string &sourceName = "<string>");

    /** \brief Write \a scene as YAML that parseScene() reads back into the same scene: objects in order
        with every primitive's world pose (position, unit quaternion [x, y, z, w] with w >= 0; numbers
        in shortest round-trip form), meshes inline (MoveIt's shape_msgs/Mesh form, world poses) and planes
        (unit coefficients, world poses), and the `ompl_grasp:` block if any of its fields is set. */
    std::string sceneToYaml(const Scene &scene);
}  // namespace ompl_grasp

#endif
