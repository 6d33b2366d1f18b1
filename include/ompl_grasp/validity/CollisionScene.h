/* ompl_grasp: FCL collision model of a robot in a scene (immutable) and per-thread query data. */
#ifndef OMPL_GRASP_VALIDITY_COLLISION_SCENE_H
#define OMPL_GRASP_VALIDITY_COLLISION_SCENE_H

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/bv/AABB.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>
#include <fcl/narrowphase/distance_request.h>
#include <fcl/narrowphase/distance_result.h>

#include "ompl_grasp/state_spaces/RobotModel.h"
#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/Scene.h"

namespace ompl_grasp
{
    /** \brief How robot links treat a scene object. */
    enum class ObjectMode
    {
        Obstacle,     ///< every robot link collides with it (default, also for the grasp target)
        HandAllowed,  ///< arm links collide with it, hand links may touch it
        Ignored       ///< not checked at all
    };

    /** \brief Construction options for CollisionScene. */
    struct CollisionSceneOptions
    {
        /** \brief Per-object mode by object id (objects not listed are obstacles). Unknown ids throw. */
        std::map<std::string, ObjectMode> objectModes;
        /** \brief Random configurations sampled at load to find link pairs that never collide
            (MoveIt-SRDF style); 0 keeps every non-adjacent pair. The sampling uses its own fixed-seed
            ompl::RNG so the filter does not depend on the global seed. */
        int selfCollisionSamples = 10000;
        /** \brief Check hand links against each other (off: the hand model is self-consistent). */
        bool handSelfCollision = false;
    };

    /** \brief One collision primitive of a robot link. */
    /** \brief A link collision element as the validity layer uses it: a primitive as in the model, or a URDF mesh
        loaded (assimp) and replaced by its convex hull \a hull (in S), \a shape then being the hull's bounding box
        about S (X_LS moved to the box centre). */
    struct ResolvedCollision
    {
        ShapeSpec shape;
        Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
        std::shared_ptr<const TriangleMesh> hull;  ///< null for a primitive
    };

    /** \brief Every link's collision elements with the meshes loaded (per link, in RobotModel::links() order).
        Throws ompl_grasp::Error naming the mesh file when it cannot be read or spans no volume. */
    std::vector<std::vector<ResolvedCollision>> resolveLinkCollisions(const RobotModel &model);

    struct RobotGeometry
    {
        int link = -1;
        bool isHand = false;
        ShapeSpec shape;
        Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
        std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
        double radius = 0.0;  ///< bounding-sphere radius about X_LS's origin
        /** \brief Half side lengths (m) of a box about X_LS's origin, axes along S, that contains the shape
            (its oriented bounding box). */
        Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
        /** \brief Centres (in S) of at most 4 spheres of radius coverRadius along the bounding box's longest
            axis whose union contains the box (and so the shape): tighter than the one bounding sphere for the long
            finger and palm links, for distance bounds against a primitive's exact distance function. */
        std::vector<Eigen::Vector3d> coverCentres;
        double coverRadius = 0.0;
        /** \brief Nearest ancestor link (or the link itself) that is not a hand link: the pose of the geometry
            relative to it depends on the hand vector only. */
        int anchorLink = -1;
    };

    /** \brief What an ObjectGeometry stands for. */
    enum class ObjectGeometryKind
    {
        Primitive,  ///< SceneObject::primitives[part] (or a SceneMesh::convexHull mesh, meshes[part], as a convex_polyhedron
                    ///< in S, the hull's bounding-box centre): \a shape is the primitive, \a geometry its FCL shape
        Mesh,       ///< SceneObject::meshes[part]: \a geometry an fcl::BVHModel<OBBRSS> (exact triangles), \a shape
                    ///< the box (in S) that bounds the mesh; S is the mesh frame moved to that box's centre. FCL 0.7's
                    ///< collide() and distance() against a BVHModel allocate (2 blocks per call, inside FCL), so
                    ///< queries that reach a mesh are not allocation-free
        Plane       ///< SceneObject::planes[part]: \a geometry and \a shape a slab (fcl::Box) kPlaneSlabWidth wide and
                    ///< kPlaneSlabDepth deep whose top face is the plane, S at its centre, z along the plane normal
    };

    /** \brief Side length (m) of the square slab that stands for a plane's half-space (see ObjectGeometryKind::Plane):
        FCL 0.7's distance query on an fcl::Halfspace dereferences a missing support function (crash), so a plane is a
        box: exact (collision and distance, to FCL's accuracy) for everything within 100 m of the plane's point
        nearest the world origin, far beyond any arm's reach. */
    constexpr double kPlaneSlabWidth = 200.0;
    /** \brief Depth (m) of a plane's slab below the plane. */
    constexpr double kPlaneSlabDepth = 100.0;

    /** \brief One collision geometry of a scene object (a primitive, a mesh or a plane), fixed in the world. */
    struct ObjectGeometry
    {
        int object = -1;  ///< index into CollisionScene::objects()
        ObjectGeometryKind kind = ObjectGeometryKind::Primitive;
        int part = 0;     ///< index into the object's primitives, meshes or planes (by \a kind; a convex-hull mesh: meshes)
        /** \brief The primitive (kind Primitive), else a box in S that contains the geometry (kind Mesh: the mesh's
            bounding box; kind Plane: the slab itself), so convex bounds (support functions, oriented boxes) taken
            from it hold for the real geometry. */
        ShapeSpec shape;
        Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
        std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
        fcl::AABB<double> aabb;  ///< world-frame bounding box
        /** \brief Half side lengths (m) of the shape's oriented bounding box about X_WS's origin, axes along S. */
        Eigen::Vector3d halfExtents = Eigen::Vector3d::Zero();
        /** \brief Centres (in S) of at most 4 spheres of radius coverRadius along the bounding box's longest
            axis whose union contains the box (and so the shape): tighter than the one bounding sphere for the long
            finger and palm links, for distance bounds against a primitive's exact distance function. */
        std::vector<Eigen::Vector3d> coverCentres;
        double coverRadius = 0.0;
    };

    /** \brief Conservative separation test of two oriented boxes (separating-axis theorem, 15 axes): false only
        when the boxes (centre and axes \a X_WA / \a X_WB, half side lengths \a eA / \a eB in m) are separated by
        more than 1e-9 m along some axis, so a false result proves that any shapes inside them do not touch. */
    bool orientedBoxesOverlap(const Eigen::Isometry3d &X_WA, const Eigen::Vector3d &eA, const Eigen::Isometry3d &X_WB,
                              const Eigen::Vector3d &eB);

    /** \brief Cheap conservative pre-test before FCL's narrow phase: false proves that robot geometry \a rg
        placed at \a X_WG and scene geometry \a og do not touch (world AABB test, then oriented-box SAT); true
        means "call FCL". */
    bool mayCollide(const RobotGeometry &rg, const Eigen::Isometry3d &X_WG, const ObjectGeometry &og);

    /** \brief What a collision query found (for diagnostics). */
    struct CollisionReport
    {
        bool collision = false;
        bool selfCollision = false;
        int linkA = -1;    ///< robot link
        int linkB = -1;    ///< second robot link for self-collisions
        int object = -1;   ///< scene object for world collisions
        /** \brief The held object (heldObject: its index) hit robot link linkA or scene object \a object. */
        int heldObject = -1;
        std::string describe(const class CollisionScene &scene) const;
    };

    /** \brief Immutable collision model: robot link primitives (from the URDF), scene object
        primitives, meshes (BVH of the exact triangles, built once per mesh and shared by copies) and planes (world
        frame), the self-collision pairs left after filtering (adjacent links,
        hand-hand pairs unless enabled, pairs never in collision over random samples) and the
        object modes. Share it across threads as shared_ptr<const CollisionScene>. */
    class CollisionScene
    {
    public:
        CollisionScene(RobotModelPtr robot, const std::vector<SceneObject> &objects,
                       const CollisionSceneOptions &options = {});

        /** \brief A copy with one object's mode changed (reuses the self-collision filter). Throws on
            unknown ids. */
        std::shared_ptr<const CollisionScene> withObjectMode(const std::string &id, ObjectMode mode) const;
        /** \brief A copy with object \a id translated by \a p_offset (m, world frame): its poses, world boxes and
            FCL placements move, the geometry is shared (a moving target at another time). Throws on unknown ids or
            a non-finite offset. */
        std::shared_ptr<const CollisionScene> withObjectTranslated(const std::string &id,
                                                                   const Eigen::Vector3d &p_offset) const;
        /** \brief A copy with one more object (checked with \a mode), e.g. the volume a moving target sweeps; the
            robot geometry and self-collision filter are reused. Throws for an empty or repeated id. */
        std::shared_ptr<const CollisionScene> withAddedObject(const SceneObject &object,
                                                              ObjectMode mode = ObjectMode::Obstacle) const;

        const RobotModelPtr &robot() const
        {
            return robot_;
        }
        const std::vector<SceneObject> &objects() const
        {
            return objects_;
        }
        /** \brief Object index by id, -1 if unknown. */
        int objectIndex(const std::string &id) const;
        ObjectMode objectMode(int object) const
        {
            return modes_[object];
        }
        const std::vector<RobotGeometry> &robotGeometries() const
        {
            return robotGeometries_;
        }
        const std::vector<ObjectGeometry> &objectGeometries() const
        {
            return objectGeometries_;
        }
        /** \brief Self-collision pairs still checked (indices into robotGeometries()). */
        const std::vector<std::pair<int, int>> &selfPairs() const
        {
            return selfPairs_;
        }
        /** \brief Number of link-geometry pairs before filtering (for reports). */
        int candidateSelfPairs() const
        {
            return candidateSelfPairs_;
        }

    private:
        /** \brief selfPairs_ from a process-wide cache keyed by the robot's kinematics, geometry and the options, or
            sampleSelfPairs() (same inputs, same pairs: the sampling has its own fixed seed). */
        void computeSelfPairs(const CollisionSceneOptions &options);
        void sampleSelfPairs(const CollisionSceneOptions &options);

        RobotModelPtr robot_;
        std::vector<SceneObject> objects_;
        std::vector<ObjectMode> modes_;
        std::vector<RobotGeometry> robotGeometries_;
        std::vector<ObjectGeometry> objectGeometries_;
        std::vector<std::pair<int, int>> selfPairs_;
        int candidateSelfPairs_ = 0;
    };

    using CollisionScenePtr = std::shared_ptr<const CollisionScene>;

    /** \brief Per-thread scratch for collision queries (Pinocchio-style Data): kinematics data, world
        poses of robot geometries, FCL request/result objects. Queries never allocate after the
        first use. */
    class CollisionData
    {
    public:
        explicit CollisionData(const CollisionScene &scene);

        RobotData robot;
        std::vector<Eigen::Isometry3d> X_WG;  ///< world pose of each robot geometry
        fcl::CollisionRequest<double> request;
        fcl::CollisionResult<double> result;
        fcl::DistanceRequest<double> distanceRequest;
        fcl::DistanceResult<double> distanceResult;
        /** \brief Cache of updateRobotGeometryCached(): the hand vector it holds and, per robot geometry, its
            pose relative to its anchor link (RobotGeometry::anchorLink) for that hand vector. */
        Eigen::VectorXd cachedHand;
        std::vector<Eigen::Isometry3d> X_AG;
        bool handCacheValid = false;
    };

    /** \brief Places every robot geometry (runs forward kinematics into data.robot). */
    void updateRobotGeometry(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                             const Eigen::VectorXd &qHand);

    /** \brief Same placement as updateRobotGeometry, faster when \a qHand is the hand vector of the previous
        call with this \a data (the typical arm-only validity check): then only the arm chain is recomputed
        (armForwardKinematics) and each hand geometry is placed from its anchor link with the cached relative pose.
        Hand link poses in data.robot.X_WL are then not updated; use updateRobotGeometry when they are needed. */
    void updateRobotGeometryCached(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                                   const Eigen::VectorXd &qHand);

    /** \brief True when the robot at (qArm, qHand) collides with an obstacle or itself. */
    bool inCollision(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                     const Eigen::VectorXd &qHand, CollisionReport *report = nullptr);

    /** \brief Same test on geometry already placed by updateRobotGeometry. */
    bool inCollisionPlaced(const CollisionScene &scene, CollisionData &data, CollisionReport *report = nullptr);

    /** \brief Re-check only the hand with another hand vector, the arm staying where the last
        updateRobotGeometry() put it (cheaper than inCollision: arm links are not re-checked). Leaves the hand
        geometry placed for \a qHand. */
    bool handVariantInCollision(const CollisionScene &scene, CollisionData &data, const Eigen::VectorXd &qHand,
                                CollisionReport *report = nullptr);

    /** \brief Smallest distance (m) between a robot geometry and an obstacle, 0 or negative when
        colliding (FCL's distance; penetration depth is not computed). Places the geometry first. */
    double obstacleClearance(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                             const Eigen::VectorXd &qHand);
}  // namespace ompl_grasp

#endif
