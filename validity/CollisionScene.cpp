#include "ompl_grasp/validity/CollisionScene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {

        inline bool collidePair(const fcl::CollisionGeometry<double> *a, const Eigen::Isometry3d &Xa,
                                const fcl::CollisionGeometry<double> *b, const Eigen::Isometry3d &Xb,
                                CollisionData &data)
        {
            data.result.clear();
            fcl::collide(a, Xa, b, Xb, data.request, data.result);
            return data.result.isCollision();
        }

        /** World AABB of an oriented box (centre and axes X_WB, half side lengths e) overlaps \a box. */
        inline bool orientedBoxAabbOverlap(const Eigen::Isometry3d &X_WB, const Eigen::Vector3d &e,
                                           const fcl::AABB<double> &box)
        {
            const Eigen::Vector3d c = X_WB.translation();
            const Eigen::Vector3d w = X_WB.linear().cwiseAbs() * e;
            for (int i = 0; i < 3; ++i)
                if (c[i] - w[i] > box.max_[i] || c[i] + w[i] < box.min_[i])
                    return false;
            return true;
        }

        /** Links that are rigidly connected or connected through one joint (possibly through links
            without geometry) are "adjacent". Returns the nearest ancestor with geometry. */
        int geometricParent(const RobotModel &model, int link, const std::vector<bool> &hasGeometry)
        {
            int l = link;
            while (model.links()[l].parentJoint >= 0)
            {
                l = model.joints()[model.links()[l].parentJoint].parentLink;
                if (hasGeometry[l])
                    return l;
            }
            return -1;
        }
    }  // namespace

    bool orientedBoxesOverlap(const Eigen::Isometry3d &X_WA, const Eigen::Vector3d &eA, const Eigen::Isometry3d &X_WB,
                              const Eigen::Vector3d &eB)
    {
        // Separating-axis test (Gottschalk, Lin, Manocha, OBBTree, SIGGRAPH 1996) in A's frame. The slack keeps
        // the test conservative against rounding; the small addition to |R| keeps the edge-edge axes of nearly
        // parallel edges (almost zero cross products) from claiming a separation.
        constexpr double kSlack = 1e-9;
        const Eigen::Matrix3d R = X_WA.linear().transpose() * X_WB.linear();
        const Eigen::Vector3d t = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
        const Eigen::Matrix3d AR = R.cwiseAbs().array() + 1e-12;
        for (int i = 0; i < 3; ++i)
            if (std::abs(t[i]) > eA[i] + AR.row(i).dot(eB) + kSlack)
                return false;
        for (int j = 0; j < 3; ++j)
            if (std::abs(t.dot(R.col(j))) > AR.col(j).dot(eA) + eB[j] + kSlack)
                return false;
        for (int i = 0; i < 3; ++i)
        {
            const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
            for (int j = 0; j < 3; ++j)
            {
                const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
                const double ra = eA[i1] * AR(i2, j) + eA[i2] * AR(i1, j);
                const double rb = eB[j1] * AR(i, j2) + eB[j2] * AR(i, j1);
                if (std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j)) > ra + rb + kSlack)
                    return false;
            }
        }
        return true;
    }

    bool mayCollide(const RobotGeometry &rg, const Eigen::Isometry3d &X_WG, const ObjectGeometry &og)
    {
        return orientedBoxAabbOverlap(X_WG, rg.halfExtents, og.aabb) &&
               orientedBoxesOverlap(X_WG, rg.halfExtents, og.X_WS, og.halfExtents);
    }

    std::string CollisionReport::describe(const CollisionScene &scene) const
    {
        if (!collision)
            return "no collision";
        const auto &links = scene.robot()->links();
        std::ostringstream os;
        if (heldObject >= 0)
        {
            os << "held object '" << scene.objects()[heldObject].id << "' collides with ";
            if (object >= 0)
                os << "object '" << scene.objects()[object].id << "'";
            else
                os << "link '" << links[linkA].name << "'";
            return os.str();
        }
        if (selfCollision)
            os << "self-collision between links '" << links[linkA].name << "' and '" << links[linkB].name << "'";
        else
            os << "link '" << links[linkA].name << "' collides with object '" << scene.objects()[object].id << "'";
        return os.str();
    }

    namespace
    {
        /** The collision geometries of scene object \a object, which is object number \a o of its scene (world
            frame; FCL shapes, meshes as BVHs, planes as slabs). Throws Error for bad meshes or planes. */
        std::vector<ObjectGeometry> buildObjectGeometries(const SceneObject &object, std::size_t o)
        {
            std::vector<ObjectGeometry> parts, out;
            for (std::size_t k = 0; k < object.primitives.size(); ++k)
            {
                const ScenePrimitive &p = object.primitives[k];
                ObjectGeometry g;
                g.kind = ObjectGeometryKind::Primitive;
                g.part = static_cast<int>(k);
                g.shape = p.shape;
                g.X_WS = p.X_WS;
                g.geometry = createCollisionGeometry(p.shape);
                parts.push_back(g);
            }
            for (std::size_t k = 0; k < object.meshes.size(); ++k)
            {
                const SceneMesh &m = object.meshes[k];
                if (!m.mesh || m.mesh->triangles.empty())
                    throwError("CollisionScene: object '", object.id, "' mesh ", k, " is empty");
                // meshes built in code skip the loaders' checks (cleanMesh): FCL must not see NaN or bad indices
                const int nv = static_cast<int>(m.mesh->vertices.size());
                for (const Eigen::Vector3d &v : m.mesh->vertices)
                    if (!v.allFinite())
                        throwError("CollisionScene: object '", object.id, "' mesh ", k, " has a non-finite vertex");
                for (const Eigen::Vector3i &t : m.mesh->triangles)
                    if (t.minCoeff() < 0 || t.maxCoeff() >= nv)
                        throwError("CollisionScene: object '", object.id, "' mesh ", k,
                                   " has a vertex index out of range [0, ", nv, ")");
                if (!m.X_WM.matrix().allFinite())
                    throwError("CollisionScene: object '", object.id, "' mesh ", k, ": pose is not finite");
                // S: the mesh frame moved to the centre of the mesh's bounding box, so the box about S bounds it
                Eigen::Vector3d lo = m.mesh->vertices.front(), hi = lo;
                for (const Eigen::Vector3d &v : m.mesh->vertices)
                {
                    lo = lo.cwiseMin(v);
                    hi = hi.cwiseMax(v);
                }
                const Eigen::Vector3d centre = (lo + hi) / 2.0;
                // a flat mesh (a single quad) has a zero extent: keep the box valid
                const Eigen::Vector3d size = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-9));
                if (m.convexHull)
                {
                    // a convex hull collides as the convex polyhedron of its vertices (in S, as for the BVH)
                    ObjectGeometry g;
                    g.kind = ObjectGeometryKind::Primitive;
                    g.part = static_cast<int>(k);
                    g.shape.type = ShapeType::ConvexPolyhedron;
                    g.shape.dimensions.clear();
                    for (const Eigen::Vector3d &v : m.mesh->vertices)
                        g.shape.vertices.push_back(v - centre);
                    g.X_WS = m.X_WM * Eigen::Translation3d(centre);
                    g.geometry = createCollisionGeometry(g.shape);
                    parts.push_back(g);
                    continue;
                }
                ObjectGeometry g;
                g.kind = ObjectGeometryKind::Mesh;
                g.part = static_cast<int>(k);
                g.shape = ShapeSpec{ShapeType::Box, {size.x(), size.y(), size.z()}};
                g.X_WS = m.X_WM * Eigen::Translation3d(centre);
                auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSS<double>>>();
                std::vector<Eigen::Vector3d> vertices;
                vertices.reserve(m.mesh->vertices.size());
                for (const Eigen::Vector3d &v : m.mesh->vertices)
                    vertices.push_back(v - centre);
                std::vector<fcl::Triangle> triangles;
                triangles.reserve(m.mesh->triangles.size());
                for (const Eigen::Vector3i &t : m.mesh->triangles)
                    triangles.emplace_back(t[0], t[1], t[2]);
                if (bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size())) !=
                        fcl::BVH_OK ||
                    bvh->addSubModel(vertices, triangles) != fcl::BVH_OK || bvh->endModel() != fcl::BVH_OK)
                    throwError("CollisionScene: object '", object.id, "' mesh ", k,
                               ": FCL could not build its bounding volume hierarchy");
                g.geometry = bvh;
                parts.push_back(g);
            }
            for (std::size_t k = 0; k < object.planes.size(); ++k)
            {
                const ScenePlane &pl = object.planes[k];
                if (!pl.coef.allFinite() || !(pl.coef.head<3>().norm() > 0.0) || !pl.X_WP.matrix().allFinite())
                    throwError("CollisionScene: object '", object.id, "' plane ", k,
                               ": coefficients and pose must be finite, the normal non-zero");
                const Eigen::Vector3d nP = pl.coef.head<3>().normalized();
                const double d = pl.coef[3] / pl.coef.head<3>().norm();
                const Eigen::Vector3d n = pl.X_WP.linear() * nP;   // outward normal in W
                const Eigen::Vector3d p0 = pl.X_WP * (-d * nP);     // point of the plane
                // the plane's point nearest the world origin, so the slab is centred under the workspace
                const Eigen::Vector3d foot = n * n.dot(p0);
                ObjectGeometry g;
                g.kind = ObjectGeometryKind::Plane;
                g.part = static_cast<int>(k);
                g.shape = ShapeSpec{ShapeType::Box, {kPlaneSlabWidth, kPlaneSlabWidth, kPlaneSlabDepth}};
                g.X_WS = Eigen::Isometry3d::Identity();
                g.X_WS.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
                g.X_WS.translation() = foot - n * (kPlaneSlabDepth / 2.0);
                g.geometry = createCollisionGeometry(g.shape);
                parts.push_back(g);
            }
            for (ObjectGeometry &g : parts)
            {
                g.object = static_cast<int>(o);
                g.halfExtents = shapeHalfExtents(g.shape);
                g.geometry->computeLocalAABB();
                const fcl::AABB<double> &local = g.geometry->aabb_local;
                g.aabb = fcl::AABB<double>(g.X_WS * local.min_, g.X_WS * local.min_);
                for (int k = 0; k < 8; ++k)
                {
                    const Eigen::Vector3d corner((k & 1) ? local.max_.x() : local.min_.x(),
                                                 (k & 2) ? local.max_.y() : local.min_.y(),
                                                 (k & 4) ? local.max_.z() : local.min_.z());
                    g.aabb += g.X_WS * corner;
                }
                out.push_back(g);
            }
            return out;
        }
    }  // namespace

    CollisionScene::CollisionScene(RobotModelPtr robot, const std::vector<SceneObject> &objects,
                                   const CollisionSceneOptions &options)
      : robot_(std::move(robot)), objects_(objects), modes_(objects.size(), ObjectMode::Obstacle)
    {
        if (!robot_)
            throwError("CollisionScene: null robot model");
        for (const auto &kv : options.objectModes)
        {
            const int o = objectIndex(kv.first);
            if (o < 0)
                throwError("CollisionScene: objectModes names unknown object '", kv.first, "'");
            modes_[o] = kv.second;
        }
        const auto &links = robot_->links();
        const std::vector<std::vector<ResolvedCollision>> resolved = resolveLinkCollisions(*robot_);
        for (std::size_t l = 0; l < links.size(); ++l)
            for (const auto &c : resolved[l])
            {
                RobotGeometry g;
                g.link = static_cast<int>(l);
                g.isHand = links[l].isHand;
                g.shape = c.shape;
                g.X_LS = c.X_LS;
                g.geometry = c.hull ? createConvexGeometry(*c.hull) : createCollisionGeometry(c.shape);
                g.radius = boundingRadius(c.shape);
                g.halfExtents = shapeHalfExtents(c.shape);
                {
                    // k boxes of half length a / k along the longest axis, each inside a sphere through its corners
                    int axis = 0;
                    g.halfExtents.maxCoeff(&axis);
                    const double a = g.halfExtents[axis];
                    const double rest = (g.halfExtents.sum() - a) / 2.0;  // mean of the two others
                    const int k = std::max(1, std::min(4, static_cast<int>(std::ceil(a / std::max(rest, 1e-4) - 1e-9))));
                    const double h = a / k;
                    Eigen::Vector3d side = g.halfExtents;
                    side[axis] = h;
                    g.coverRadius = k == 1 ? std::min(side.norm(), g.radius) : side.norm();
                    for (int i = 0; i < k; ++i)
                    {
                        Eigen::Vector3d c = Eigen::Vector3d::Zero();
                        c[axis] = -a + h * (2 * i + 1);
                        g.coverCentres.push_back(c);
                    }
                }
                g.anchorLink = static_cast<int>(l);
                while (links[g.anchorLink].isHand && links[g.anchorLink].parentJoint >= 0)
                    g.anchorLink = robot_->joints()[links[g.anchorLink].parentJoint].parentLink;
                robotGeometries_.push_back(g);
            }
        for (std::size_t o = 0; o < objects_.size(); ++o)
            for (ObjectGeometry &g : buildObjectGeometries(objects_[o], o))
                objectGeometries_.push_back(std::move(g));
        computeSelfPairs(options);
    }

    std::shared_ptr<const CollisionScene> CollisionScene::withObjectMode(const std::string &id, ObjectMode mode) const
    {
        const int o = objectIndex(id);
        if (o < 0)
            throwError("CollisionScene::withObjectMode: unknown object '", id, "'");
        auto copy = std::make_shared<CollisionScene>(*this);
        copy->modes_[o] = mode;
        return copy;
    }

    std::shared_ptr<const CollisionScene> CollisionScene::withObjectTranslated(const std::string &id,
                                                                               const Eigen::Vector3d &p_offset) const
    {
        const int o = objectIndex(id);
        if (o < 0)
            throwError("CollisionScene::withObjectTranslated: unknown object '", id, "'");
        if (!p_offset.allFinite())
            throwError("CollisionScene::withObjectTranslated: offset must be finite");
        auto copy = std::make_shared<CollisionScene>(*this);
        SceneObject &object = copy->objects_[o];
        for (ScenePrimitive &p : object.primitives)
            p.X_WS.pretranslate(p_offset);
        for (SceneMesh &m : object.meshes)
            m.X_WM.pretranslate(p_offset);
        for (ScenePlane &p : object.planes)
            p.X_WP.pretranslate(p_offset);
        // the FCL geometries are shared: only the world poses and boxes move
        for (ObjectGeometry &g : copy->objectGeometries_)
            if (g.object == o)
            {
                g.X_WS.pretranslate(p_offset);
                g.aabb.min_ += p_offset;
                g.aabb.max_ += p_offset;
            }
        return copy;
    }

    std::shared_ptr<const CollisionScene> CollisionScene::withAddedObject(const SceneObject &object,
                                                                          ObjectMode mode) const
    {
        if (object.id.empty() || objectIndex(object.id) >= 0)
            throwError("CollisionScene::withAddedObject: the id '", object.id, "' is empty or already used");
        auto copy = std::make_shared<CollisionScene>(*this);
        copy->objects_.push_back(object);
        copy->modes_.push_back(mode);
        for (ObjectGeometry &g : buildObjectGeometries(object, copy->objects_.size() - 1))
            copy->objectGeometries_.push_back(std::move(g));
        return copy;
    }

    int CollisionScene::objectIndex(const std::string &id) const
    {
        for (std::size_t i = 0; i < objects_.size(); ++i)
            if (objects_[i].id == id)
                return static_cast<int>(i);
        return -1;
    }

    namespace
    {
        /** Everything the self-pair filter depends on, as bytes: the kinematics (joints, limits, mimics, the base
            pose: FCL's results may differ in the last bit with the world placement), the robot geometries (hull
            vertices of mesh links included), the open hand and the options. Equal keys give equal pairs. */
        std::string selfPairKey(const RobotModel &model, const std::vector<RobotGeometry> &geoms,
                                const CollisionSceneOptions &options)
        {
            std::string k;
            auto put = [&k](const void *p, std::size_t n) { k.append(static_cast<const char *>(p), n); };
            auto num = [&put](double v) { put(&v, sizeof v); };
            auto pose = [&num](const Eigen::Isometry3d &X) {
                for (int i = 0; i < 12; ++i)
                    num(X.matrix().data()[i]);
            };
            num(options.selfCollisionSamples);
            num(options.handSelfCollision ? 1.0 : 0.0);
            pose(model.basePose());
            for (const RobotJoint &j : model.joints())
            {
                const double v[] = {static_cast<double>(j.type), static_cast<double>(j.parentLink),
                                    static_cast<double>(j.childLink), j.axis.x(), j.axis.y(), j.axis.z(), j.lower,
                                    j.upper, static_cast<double>(j.index), j.isArm ? 1.0 : 0.0,
                                    static_cast<double>(j.mimicIndex), j.mimicMultiplier, j.mimicOffset};
                put(v, sizeof v);
                pose(j.X_PJ);
            }
            for (const RobotLink &l : model.links())
                num(l.parentJoint);
            for (int i = 0; i < model.openHand().size(); ++i)
                num(model.openHand()[i]);
            for (const RobotGeometry &g : geoms)
            {
                num(g.link);
                num(g.isHand ? 1.0 : 0.0);
                num(static_cast<double>(g.shape.type));
                for (double d : g.shape.dimensions)
                    num(d);
                pose(g.X_LS);
                num(g.radius);
                if (const auto *convex = dynamic_cast<const fcl::Convex<double> *>(g.geometry.get()))
                    for (const Eigen::Vector3d &v : convex->getVertices())
                        put(v.data(), 3 * sizeof(double));
            }
            return k;
        }

        /** Process-wide: each GraspProblem of the same robot (a sweep, a benchmark, a conveyor's objects) would
            otherwise sample the same 10,000 configurations again (most of a problem's set-up time). */
        struct SelfPairCache
        {
            std::mutex mutex;
            std::map<std::string, std::pair<std::vector<std::pair<int, int>>, int>> entries;
        };
        SelfPairCache &selfPairCache()
        {
            static SelfPairCache cache;
            return cache;
        }
    }  // namespace

    void CollisionScene::computeSelfPairs(const CollisionSceneOptions &options)
    {
        const std::string key = selfPairKey(*robot_, robotGeometries_, options);
        {
            SelfPairCache &cache = selfPairCache();
            std::lock_guard<std::mutex> lock(cache.mutex);
            const auto it = cache.entries.find(key);
            if (it != cache.entries.end())
            {
                selfPairs_ = it->second.first;
                candidateSelfPairs_ = it->second.second;
                return;
            }
        }
        sampleSelfPairs(options);
        SelfPairCache &cache = selfPairCache();
        std::lock_guard<std::mutex> lock(cache.mutex);
        if (cache.entries.size() >= 32)  // a bounded cache: a process that loads many robots recomputes
            cache.entries.clear();
        cache.entries[key] = {selfPairs_, candidateSelfPairs_};
    }

    void CollisionScene::sampleSelfPairs(const CollisionSceneOptions &options)
    {
        const RobotModel &model = *robot_;
        std::vector<bool> hasGeometry(model.links().size(), false);
        for (const auto &g : robotGeometries_)
            hasGeometry[g.link] = true;
        std::vector<std::pair<int, int>> candidates;
        const int n = static_cast<int>(robotGeometries_.size());
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b)
            {
                const RobotGeometry &ga = robotGeometries_[a], &gb = robotGeometries_[b];
                if (ga.link == gb.link)
                    continue;
                if (ga.isHand && gb.isHand && !options.handSelfCollision)
                    continue;
                if (geometricParent(model, ga.link, hasGeometry) == gb.link ||
                    geometricParent(model, gb.link, hasGeometry) == ga.link)
                    continue;
                candidates.emplace_back(a, b);
            }
        candidateSelfPairs_ = static_cast<int>(candidates.size());
        if (options.selfCollisionSamples <= 0)
        {
            selfPairs_ = candidates;
            return;
        }
        // Sample configurations (arm and hand uniformly in their limits). A pair is dropped when its
        // bounding spheres never came within kMargin of touching (it can't collide: conservative, since
        // the spheres over-approximate the links), or when it collided in every sample (structural
        // overlap, like MoveIt's "always in collision").
        constexpr double kMargin = 0.02;
        std::vector<double> closest(candidates.size(), std::numeric_limits<double>::infinity());
        std::vector<int> hits(candidates.size(), 0);
        CollisionData data(*this);
        ompl::RNG rng(20101u);
        Eigen::VectorXd qHand = model.openHand();
        ArmVector q = ArmVector::Zero();
        for (int s = 0; s < options.selfCollisionSamples; ++s)
        {
            for (int i = 0; i < model.armDof(); ++i)
                q[i] = rng.uniformReal(model.armLower()[i], model.armUpper()[i]);
            for (int j : model.handJoints())
            {
                const RobotJoint &rj = model.joints()[j];
                qHand[rj.index] = rng.uniformReal(rj.lower, rj.upper);
            }
            model.applyMimic(qHand);
            updateRobotGeometry(*this, data, q, qHand);
            for (std::size_t k = 0; k < candidates.size(); ++k)
            {
                const int a = candidates[k].first, b = candidates[k].second;
                const double gap = (data.X_WG[a].translation() - data.X_WG[b].translation()).norm() -
                                   robotGeometries_[a].radius - robotGeometries_[b].radius;
                closest[k] = std::min(closest[k], gap);
                if (gap > 0.0)
                    continue;
                if (collidePair(robotGeometries_[a].geometry.get(), data.X_WG[a], robotGeometries_[b].geometry.get(),
                                data.X_WG[b], data))
                    ++hits[k];
            }
        }
        selfPairs_.clear();
        for (std::size_t k = 0; k < candidates.size(); ++k)
            if (closest[k] <= kMargin && hits[k] < options.selfCollisionSamples)
                selfPairs_.push_back(candidates[k]);
    }

    std::vector<std::vector<ResolvedCollision>> resolveLinkCollisions(const RobotModel &model)
    {
        std::vector<std::vector<ResolvedCollision>> out(model.links().size());
        std::map<std::pair<std::string, std::vector<double>>, std::shared_ptr<const TriangleMesh>> hulls;
        for (std::size_t l = 0; l < model.links().size(); ++l)
            for (const LinkCollision &c : model.links()[l].collisions)
            {
                ResolvedCollision r;
                r.shape = c.shape;
                r.X_LS = c.X_LS;
                if (!c.meshFile.empty())
                {
                    const std::string context = model.source() + ": link '" + model.links()[l].name + "' mesh '" +
                                                c.meshFile + "'";
                    auto &hull = hulls[{c.meshFile, {c.meshScale.x(), c.meshScale.y(), c.meshScale.z()}}];
                    if (!hull)
                    {
                        const TriangleMesh mesh = loadMeshFile(c.meshFile, c.meshScale);
                        hull = std::make_shared<const TriangleMesh>(convexHullMesh(mesh.vertices, context));
                    }
                    Eigen::Vector3d lo = hull->vertices.front(), hi = lo;
                    for (const Eigen::Vector3d &v : hull->vertices)
                    {
                        lo = lo.cwiseMin(v);
                        hi = hi.cwiseMax(v);
                    }
                    const Eigen::Vector3d centre = (lo + hi) / 2.0, size = hi - lo;
                    auto shifted = std::make_shared<TriangleMesh>(*hull);
                    for (Eigen::Vector3d &v : shifted->vertices)
                        v -= centre;
                    r.hull = shifted;
                    r.shape = ShapeSpec{ShapeType::Box, {size.x(), size.y(), size.z()}};
                    r.X_LS = c.X_LS * Eigen::Translation3d(centre);
                }
                out[l].push_back(r);
            }
        return out;
    }

    CollisionData::CollisionData(const CollisionScene &scene)
      : robot(*scene.robot()), X_WG(scene.robotGeometries().size(), Eigen::Isometry3d::Identity())
    {
        request.num_max_contacts = 1;
        request.enable_contact = false;
        result.clear();
    }

    void updateRobotGeometry(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                             const Eigen::VectorXd &qHand)
    {
        forwardKinematics(*scene.robot(), data.robot, qArm, qHand);
        const auto &geoms = scene.robotGeometries();
        for (std::size_t g = 0; g < geoms.size(); ++g)
            data.X_WG[g] = data.robot.X_WL[geoms[g].link] * geoms[g].X_LS;
    }

    void updateRobotGeometryCached(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                                   const Eigen::VectorXd &qHand)
    {
        const auto &geoms = scene.robotGeometries();
        if (!data.handCacheValid || data.cachedHand.size() != qHand.size() || data.cachedHand != qHand)
        {
            updateRobotGeometry(scene, data, qArm, qHand);
            data.X_AG.resize(geoms.size());
            for (std::size_t g = 0; g < geoms.size(); ++g)
                data.X_AG[g] = data.robot.X_WL[geoms[g].anchorLink].inverse() * data.X_WG[g];
            data.cachedHand = qHand;
            data.handCacheValid = true;
            return;
        }
        armForwardKinematics(*scene.robot(), data.robot, qArm);
        for (std::size_t g = 0; g < geoms.size(); ++g)
            data.X_WG[g] = geoms[g].isHand ? data.robot.X_WL[geoms[g].anchorLink] * data.X_AG[g]
                                           : data.robot.X_WL[geoms[g].link] * geoms[g].X_LS;
    }

    namespace
    {
        /** The filtered self-collision pairs at the placed geometry poses data.X_WG (only pairs with a hand
            geometry when \a handOnly); fills \a report (collision or cleared). */
        bool selfPairsInCollision(const CollisionScene &scene, CollisionData &data, bool handOnly,
                                  CollisionReport *report)
        {
            const auto &geoms = scene.robotGeometries();
            for (const auto &p : scene.selfPairs())
            {
                const RobotGeometry &a = geoms[p.first], &b = geoms[p.second];
                if (handOnly && !a.isHand && !b.isHand)
                    continue;
                const double r = a.radius + b.radius;
                if ((data.X_WG[p.first].translation() - data.X_WG[p.second].translation()).squaredNorm() > r * r)
                    continue;
                if (!orientedBoxesOverlap(data.X_WG[p.first], a.halfExtents, data.X_WG[p.second], b.halfExtents))
                    continue;
                if (collidePair(a.geometry.get(), data.X_WG[p.first], b.geometry.get(), data.X_WG[p.second], data))
                {
                    if (report)
                    {
                        *report = CollisionReport();
                        report->collision = true;
                        report->selfCollision = true;
                        report->linkA = a.link;
                        report->linkB = b.link;
                    }
                    return true;
                }
            }
            if (report)
                *report = CollisionReport();
            return false;
        }
    }  // namespace

    bool inCollisionPlaced(const CollisionScene &scene, CollisionData &data, CollisionReport *report)
    {
        const auto &geoms = scene.robotGeometries();
        const auto &objs = scene.objectGeometries();
        for (std::size_t g = 0; g < geoms.size(); ++g)
        {
            const RobotGeometry &rg = geoms[g];
            const Eigen::Isometry3d &X = data.X_WG[g];
            // world AABB of the geometry's oriented box, tighter than its bounding sphere for long links
            const Eigen::Vector3d c = X.translation();
            const Eigen::Vector3d w = X.linear().cwiseAbs() * rg.halfExtents;
            for (const ObjectGeometry &og : objs)
            {
                if (c.x() - w.x() > og.aabb.max_.x() || c.x() + w.x() < og.aabb.min_.x() ||
                    c.y() - w.y() > og.aabb.max_.y() || c.y() + w.y() < og.aabb.min_.y() ||
                    c.z() - w.z() > og.aabb.max_.z() || c.z() + w.z() < og.aabb.min_.z())
                    continue;
                const ObjectMode mode = scene.objectMode(og.object);
                if (mode == ObjectMode::Ignored || (mode == ObjectMode::HandAllowed && rg.isHand))
                    continue;
                if (!orientedBoxesOverlap(X, rg.halfExtents, og.X_WS, og.halfExtents))
                    continue;
                if (collidePair(rg.geometry.get(), data.X_WG[g], og.geometry.get(), og.X_WS, data))
                {
                    if (report)
                    {
                        *report = CollisionReport();
                        report->collision = true;
                        report->linkA = rg.link;
                        report->object = og.object;
                    }
                    return true;
                }
            }
        }
        return selfPairsInCollision(scene, data, false, report);
    }

    bool handVariantInCollision(const CollisionScene &scene, CollisionData &data, const Eigen::VectorXd &qHand,
                                CollisionReport *report)
    {
        const RobotModel &model = *scene.robot();
        auto &X = data.robot.X_WL;
        for (const RobotJoint &j : model.joints())
            if (model.links()[j.childLink].isHand)
                X[j.childLink] = X[j.parentLink] * jointTransform(j, j.type == JointType::Fixed ? 0.0 : qHand[j.index]);
        data.robot.qHand = qHand;
        const auto &geoms = scene.robotGeometries();
        for (std::size_t g = 0; g < geoms.size(); ++g)
        {
            if (!geoms[g].isHand)
                continue;
            data.X_WG[g] = X[geoms[g].link] * geoms[g].X_LS;
            for (const ObjectGeometry &og : scene.objectGeometries())
            {
                if (scene.objectMode(og.object) != ObjectMode::Obstacle || !mayCollide(geoms[g], data.X_WG[g], og))
                    continue;
                if (collidePair(geoms[g].geometry.get(), data.X_WG[g], og.geometry.get(), og.X_WS, data))
                {
                    if (report)
                    {
                        *report = CollisionReport();
                        report->collision = true;
                        report->linkA = geoms[g].link;
                        report->object = og.object;
                    }
                    return true;
                }
            }
        }
        return selfPairsInCollision(scene, data, true, report);
    }

    bool inCollision(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                     const Eigen::VectorXd &qHand, CollisionReport *report)
    {
        updateRobotGeometry(scene, data, qArm, qHand);
        return inCollisionPlaced(scene, data, report);
    }

    double obstacleClearance(const CollisionScene &scene, CollisionData &data, const ArmVector &qArm,
                             const Eigen::VectorXd &qHand)
    {
        updateRobotGeometry(scene, data, qArm, qHand);
        const auto &geoms = scene.robotGeometries();
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t g = 0; g < geoms.size(); ++g)
            for (const ObjectGeometry &og : scene.objectGeometries())
            {
                const ObjectMode mode = scene.objectMode(og.object);
                if (mode == ObjectMode::Ignored || (mode == ObjectMode::HandAllowed && geoms[g].isHand))
                    continue;
                data.distanceResult.clear();
                const double d = fcl::distance(geoms[g].geometry.get(), data.X_WG[g], og.geometry.get(), og.X_WS,
                                               data.distanceRequest, data.distanceResult);
                best = std::min(best, d);
            }
        return best;
    }
}  // namespace ompl_grasp
