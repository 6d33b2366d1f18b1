/* MuJoCo model of validateGraspPhysics(): the MJCF text generated from the robot's link tree and the scene, and its
   compilation. */
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <limits>
#include <mutex>
#include <sstream>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/Mesh.h"
#include "PhysicsInternal.h"

namespace ompl_grasp
{
    namespace physics_detail
    {
        namespace
        {
            constexpr double kArmArmature = 2.0;      // kg m^2: heavy arm joints; the arm is driven kinematically
            constexpr double kFingerArmature = 0.01;  // kg m^2: reflected inertia of a BH finger motor, its gears
            constexpr double kFingerDamping = 0.05;   // N m s / rad: passive joint damping of the hand joints
            constexpr double kArmLinkDensity = 1000.0;  // kg / m^3 of the arm links' collision volume
            constexpr double kMinMovingMass = 0.02;     // kg, bodies on a movable joint without collision geometry
            constexpr int kMeshSegments = 32;           // sides of the cone / truncated cone meshes

            std::string num(double v)
            {
                std::ostringstream os;
                os << std::setprecision(12) << (std::abs(v) < 1e-15 ? 0.0 : v);
                return os.str();
            }

            std::string vec3(const Eigen::Vector3d &v)
            {
                return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
            }

            /** pos="..." quat="w x y z" of a pose. */
            std::string poseAttrs(const Eigen::Isometry3d &X)
            {
                const Eigen::Quaterniond q(X.linear());
                return "pos=\"" + vec3(X.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " +
                       num(q.y()) + " " + num(q.z()) + "\"";
            }

            std::string xmlEscape(const std::string &s)
            {
                std::string out;
                for (char c : s)
                {
                    switch (c)
                    {
                        case '&':
                            out += "&amp;";
                            break;
                        case '<':
                            out += "&lt;";
                            break;
                        case '>':
                            out += "&gt;";
                            break;
                        case '"':
                            out += "&quot;";
                            break;
                        case '\'':
                            out += "&apos;";
                            break;
                        default:
                            out += c;
                    }
                }
                return out;
            }

            /** Volume of a shape (m^3). */
            double shapeVolume(const ShapeSpec &s)
            {
                const auto &d = s.dimensions;
                switch (s.type)
                {
                    case ShapeType::Box:
                        return d[0] * d[1] * d[2];
                    case ShapeType::Sphere:
                        return 4.0 / 3.0 * M_PI * d[0] * d[0] * d[0];
                    case ShapeType::Cylinder:
                        return M_PI * d[1] * d[1] * d[0];
                    case ShapeType::Cone:
                        return M_PI * d[1] * d[1] * d[0] / 3.0;
                    case ShapeType::Ellipsoid:
                        return 4.0 / 3.0 * M_PI * d[0] * d[1] * d[2];
                    case ShapeType::Capsule:
                        return M_PI * d[1] * d[1] * d[0] + 4.0 / 3.0 * M_PI * d[1] * d[1] * d[1];
                    case ShapeType::TruncatedCone:
                        return M_PI * d[0] / 3.0 * (d[1] * d[1] + d[1] * d[2] + d[2] * d[2]);
                    case ShapeType::ConvexPolyhedron:
                        return meshSignedVolume(convexHullMesh(s.vertices, "shapeVolume"));
                }
                return 0.0;
            }

            /** Writes MJCF geoms (and the mesh assets they need). */
            class MjcfWriter
            {
            public:
                /** One geom element for \a shape at pose X (in the enclosing body), with extra attributes. */
                std::string geom(const std::string &name, const ShapeSpec &shape, const Eigen::Isometry3d &X,
                                 const std::string &extra)
                {
                    const auto &d = shape.dimensions;
                    std::string typeAndSize;
                    switch (shape.type)
                    {
                        case ShapeType::Box:
                            typeAndSize = "type=\"box\" size=\"" + num(d[0] / 2) + " " + num(d[1] / 2) + " " +
                                          num(d[2] / 2) + "\"";
                            break;
                        case ShapeType::Sphere:
                            typeAndSize = "type=\"sphere\" size=\"" + num(d[0]) + "\"";
                            break;
                        case ShapeType::Cylinder:
                            typeAndSize = "type=\"cylinder\" size=\"" + num(d[1]) + " " + num(d[0] / 2) + "\"";
                            break;
                        case ShapeType::Capsule:
                            typeAndSize = "type=\"capsule\" size=\"" + num(d[1]) + " " + num(d[0] / 2) + "\"";
                            break;
                        case ShapeType::Ellipsoid:
                            typeAndSize =
                                "type=\"ellipsoid\" size=\"" + num(d[0]) + " " + num(d[1]) + " " + num(d[2]) + "\"";
                            break;
                        case ShapeType::Cone:
                            typeAndSize = "type=\"mesh\" mesh=\"" + frustumMesh(d[0], d[1], 0.0) + "\"";
                            break;
                        case ShapeType::TruncatedCone:
                            typeAndSize = "type=\"mesh\" mesh=\"" + frustumMesh(d[0], d[1], d[2]) + "\"";
                            break;
                        case ShapeType::ConvexPolyhedron:
                            typeAndSize = "type=\"mesh\" mesh=\"" + pointsMesh(shape.vertices) + "\"";
                            break;
                    }
                    return "<geom name=\"" + xmlEscape(name) + "\" " + typeAndSize + " " + poseAttrs(X) + " " + extra +
                           "/>\n";
                }

                /** A static mesh geom at pose X (MuJoCo collides with the convex hull of a mesh, so only a convex
                    \a mesh is exact: the caller checks that). */
                std::string meshGeom(const std::string &name, const TriangleMesh &mesh, const Eigen::Isometry3d &X,
                                     const std::string &extra)
                {
                    const std::string meshName = "mesh" + std::to_string(meshCount_++);
                    std::ostringstream v, f;
                    for (const Eigen::Vector3d &p : mesh.vertices)
                        v << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << " ";
                    for (const Eigen::Vector3i &t : mesh.triangles)
                        f << t[0] << " " << t[1] << " " << t[2] << " ";
                    assets_ += "    <mesh name=\"" + meshName + "\" vertex=\"" + v.str() + "\" face=\"" + f.str() +
                               "\"/>\n";
                    return "<geom name=\"" + xmlEscape(name) + "\" type=\"mesh\" mesh=\"" + meshName + "\" " +
                           poseAttrs(X) + " " + extra + "/>\n";
                }

                /** A static plane geom: MuJoCo's plane is the half-space z <= 0 of its frame X (infinite for
                    collision; \a halfSize is its drawn size). */
                std::string planeGeom(const std::string &name, const Eigen::Isometry3d &X, double halfSize,
                                      const std::string &extra)
                {
                    return "<geom name=\"" + xmlEscape(name) + "\" type=\"plane\" size=\"" + num(halfSize) + " " +
                           num(halfSize) + " 0.1\" " + poseAttrs(X) + " " + extra + "/>\n";
                }

                const std::string &assets() const
                {
                    return assets_;
                }

            private:
                /** Convex mesh of a (truncated) cone, base radius rb at z = -h/2, top radius rt at z = +h/2; MuJoCo
                    takes the convex hull of the vertices. Returns the mesh name. */
                std::string frustumMesh(double h, double rb, double rt)
                {
                    const std::string name = "mesh" + std::to_string(meshCount_++);
                    std::ostringstream v;
                    for (int ring = 0; ring < 2; ++ring)
                    {
                        const double r = ring == 0 ? rb : rt;
                        const double z = ring == 0 ? -h / 2 : h / 2;
                        if (r <= 0.0)
                        {
                            v << "0 0 " << num(z) << " ";
                            continue;
                        }
                        for (int k = 0; k < kMeshSegments; ++k)
                        {
                            const double a = 2.0 * M_PI * k / kMeshSegments;
                            v << num(r * std::cos(a)) << " " << num(r * std::sin(a)) << " " << num(z) << " ";
                        }
                    }
                    assets_ += "    <mesh name=\"" + name + "\" vertex=\"" + v.str() + "\"/>\n";
                    return name;
                }

                /** A mesh of \a points (MuJoCo takes their convex hull). Returns the mesh name. */
                std::string pointsMesh(const std::vector<Eigen::Vector3d> &points)
                {
                    const std::string name = "mesh" + std::to_string(meshCount_++);
                    std::ostringstream v;
                    for (const Eigen::Vector3d &p : points)
                        v << num(p.x()) << " " << num(p.y()) << " " << num(p.z()) << " ";
                    assets_ += "    <mesh name=\"" + name + "\" vertex=\"" + v.str() + "\"/>\n";
                    return name;
                }

                std::string assets_;
                int meshCount_ = 0;
            };

            bool finiteIn(double v, double lo, double hi)
            {
                return std::isfinite(v) && v >= lo && v <= hi;
            }

            void checkOption(bool ok, const char *field, const char *rule, double value)
            {
                if (!ok)
                    throwError("validateGraspPhysics: options.", field, " must be ", rule, ", got ", value);
            }

            struct LinkMass
            {
                double mass = 0.0;
                Eigen::Vector3d com = Eigen::Vector3d::Zero();
                double inertia = 0.0;  // isotropic approximation (kg m^2)
            };

            /** Link masses from the collision volumes (URDF meshes: their hulls' bounding boxes, \a cols). */
            std::vector<LinkMass> linkMasses(const RobotModel &model, const PhysicsOptions &options,
                                             const std::vector<std::vector<ResolvedCollision>> &cols)
            {
                const auto &links = model.links();
                std::vector<LinkMass> out(links.size());
                double handVolume = 0.0;
                for (std::size_t i = 0; i < links.size(); ++i)
                    if (links[i].isHand)
                        for (const auto &c : cols[i])
                            handVolume += shapeVolume(c.shape);
                for (std::size_t i = 0; i < links.size(); ++i)
                {
                    const RobotLink &l = links[i];
                    const bool moving = l.parentJoint >= 0 && model.joints()[l.parentJoint].type != JointType::Fixed;
                    LinkMass &lm = out[i];
                    double volume = 0.0;
                    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
                    for (const auto &c : cols[i])
                    {
                        const double v = shapeVolume(c.shape);
                        volume += v;
                        weighted += v * c.X_LS.translation();
                    }
                    if (volume > 0.0)
                    {
                        lm.com = weighted / volume;
                        lm.mass = l.isHand ? options.handMass * volume / std::max(handVolume, 1e-12)
                                           : kArmLinkDensity * volume;
                        for (const auto &c : cols[i])
                        {
                            const double m = lm.mass * shapeVolume(c.shape) / volume;
                            const double r = shapeHalfExtents(c.shape).norm();
                            lm.inertia += 0.4 * m * r * r + m * (c.X_LS.translation() - lm.com).squaredNorm();
                        }
                    }
                    if (moving && lm.mass < kMinMovingMass)
                    {
                        lm.mass = kMinMovingMass;
                        lm.inertia = std::max(lm.inertia, 0.4 * kMinMovingMass * 0.02 * 0.02);
                    }
                    lm.inertia = std::max(lm.inertia, 1e-7);
                }
                return out;
            }

        }  // namespace

        SupportPad supportPad(const std::vector<SceneObject> &objects, std::size_t targetIndex)
        {
            constexpr double kMinGap = 1e-3, kMaxGap = 0.05, kPadMargin = 0.05;  // m
            auto worldBox = [](const ScenePrimitive &p, Eigen::Vector3d &lo, Eigen::Vector3d &hi) {
                const Eigen::Vector3d w = p.X_WS.linear().cwiseAbs() * shapeHalfExtents(p.shape);
                lo = p.X_WS.translation() - w;
                hi = p.X_WS.translation() + w;
            };
            Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
            Eigen::Vector3d hi = -lo, l, h;
            for (const auto &p : objects[targetIndex].primitives)
            {
                worldBox(p, l, h);
                lo = lo.cwiseMin(l);
                hi = hi.cwiseMax(h);
            }
            for (const SceneMesh &m : objects[targetIndex].meshes)
                for (const Eigen::Vector3d &v : m.mesh->vertices)
                {
                    lo = lo.cwiseMin(m.X_WM * v);
                    hi = hi.cwiseMax(m.X_WM * v);
                }
            SupportPad pad;
            std::size_t padPrimitive = 0;
            double top = -std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < objects.size(); ++i)
                for (std::size_t k = 0; k < objects[i].primitives.size(); ++k)
                {
                    if (i == targetIndex)
                        continue;
                    worldBox(objects[i].primitives[k], l, h);
                    const bool under = l.x() < hi.x() && h.x() > lo.x() && l.y() < hi.y() && h.y() > lo.y() &&
                                       h.z() <= lo.z() + kMinGap;
                    if (under && h.z() > top)
                    {
                        top = h.z();
                        pad.object = i;
                        padPrimitive = k;
                    }
                }
            const double gap = lo.z() - top;
            if (!(gap > kMinGap && gap <= kMaxGap))
                return pad;
            // the pad reaches kPadMargin beyond the footprint (within the support's box), so that an object the
            // fingers push aside slides on it rather than tipping over its edge
            worldBox(objects[pad.object].primitives[padPrimitive], l, h);
            const Eigen::Vector2d padLo = (lo.head<2>() - Eigen::Vector2d::Constant(kPadMargin)).cwiseMax(l.head<2>());
            const Eigen::Vector2d padHi = (hi.head<2>() + Eigen::Vector2d::Constant(kPadMargin)).cwiseMin(h.head<2>());
            pad.present = true;
            pad.centre << 0.5 * (padLo + padHi), 0.5 * (lo.z() + top);
            pad.halfSize << 0.5 * (padHi - padLo), 0.5 * gap;
            pad.geomName = "pad:" + std::to_string(pad.object) + ":" + objects[pad.object].id;
            return pad;
        }

        void validateOptions(const PhysicsOptions &o)
        {
            const double inf = std::numeric_limits<double>::infinity();
            checkOption(finiteIn(o.objectMass, 1e-6, inf), "objectMass", "a finite value > 0 (kg)", o.objectMass);
            checkOption(finiteIn(o.friction, 1e-6, inf), "friction", "a finite value > 0", o.friction);
            checkOption(finiteIn(o.torsionalFriction, 0.0, inf), "torsionalFriction", "a finite value >= 0 (m)",
                        o.torsionalFriction);
            checkOption(finiteIn(o.liftHeight, 1e-6, inf), "liftHeight", "a finite value > 0 (m)", o.liftHeight);
            checkOption(finiteIn(o.postGraspSpeed, 1e-6, inf), "postGraspSpeed", "a finite value > 0 (m/s)",
                        o.postGraspSpeed);
            checkOption(finiteIn(o.postGraspAcceleration, 1e-6, inf), "postGraspAcceleration",
                        "a finite value > 0 (m/s^2)", o.postGraspAcceleration);
            checkOption(finiteIn(o.shakeAmplitude, 0.0, std::isfinite(o.liftHeight) ? o.liftHeight : inf),
                        "shakeAmplitude", "in [0, liftHeight] (m)", o.shakeAmplitude);
            checkOption(finiteIn(o.shakeFrequency, 1e-6, inf), "shakeFrequency", "a finite value > 0 (Hz)",
                        o.shakeFrequency);
            checkOption(finiteIn(o.shakeDuration, 0.0, inf), "shakeDuration", "a finite value >= 0 (s)",
                        o.shakeDuration);
            if (!o.shakeAxis.allFinite() || o.shakeAxis.norm() < 1e-9)
                throwError("validateGraspPhysics: options.shakeAxis must be a finite non-zero vector, got (",
                           o.shakeAxis.x(), ", ", o.shakeAxis.y(), ", ", o.shakeAxis.z(), ")");
            checkOption(finiteIn(o.shakeClearance, 0.0, inf), "shakeClearance", "a finite value >= 0 (m)",
                        o.shakeClearance);
            checkOption(finiteIn(o.maxDrift, 1e-9, inf), "maxDrift", "a finite value > 0 (m)", o.maxDrift);
            checkOption(std::isfinite(o.timestep) && o.timestep > 0.0 && o.timestep <= 0.005, "timestep",
                        "in (0, 0.005] (s)", o.timestep);
            checkOption(finiteIn(o.fingerTorque, 1e-9, inf), "fingerTorque", "a finite value > 0 (N m)",
                        o.fingerTorque);
            checkOption(finiteIn(o.spreadTorque, 1e-9, inf), "spreadTorque", "a finite value > 0 (N m)",
                        o.spreadTorque);
            checkOption(finiteIn(o.handMass, 1e-6, inf), "handMass", "a finite value > 0 (kg)", o.handMass);
            checkOption(finiteIn(o.approachSpeed, 1e-9, inf), "approachSpeed", "a finite value > 0 (m/s)",
                        o.approachSpeed);
            checkOption(finiteIn(o.closeSpeed, 1e-9, inf), "closeSpeed", "a finite value > 0 (rad/s)", o.closeSpeed);
            checkOption(finiteIn(o.settleTime, 0.0, inf), "settleTime", "a finite value >= 0 (s)", o.settleTime);
            checkOption(finiteIn(o.holdTime, 0.0, inf), "holdTime", "a finite value >= 0 (s)", o.holdTime);
            checkOption(finiteIn(o.liftDuration, 1e-6, inf), "liftDuration", "a finite value > 0 (s)", o.liftDuration);
            checkOption(finiteIn(o.impratio, 1.0, inf), "impratio", "a finite value >= 1", o.impratio);
            checkOption(finiteIn(o.contactTimeConstant, 2.0 * o.timestep, inf), "contactTimeConstant",
                        "a finite value >= 2 timestep (s)", o.contactTimeConstant);
        }

        Eigen::Isometry3d targetFrame(const SceneObject &target)
        {
            return target.primitives.empty() ? target.meshes.front().X_WM : target.primitives.front().X_WS;
        }

        std::vector<Eigen::Vector3d> targetExtremePoints(const SceneObject &target)
        {
            std::vector<Eigen::Vector3d> points;
            const Eigen::Isometry3d X_OW = targetFrame(target).inverse();
            for (const auto &prim : target.primitives)
            {
                const Eigen::Isometry3d X_OS = X_OW * prim.X_WS;
                const Eigen::Vector3d e = shapeHalfExtents(prim.shape);
                for (int a = 0; a < 3; ++a)
                    for (int sgn = -1; sgn <= 1; sgn += 2)
                        points.push_back(X_OS * (sgn * e[a] * Eigen::Vector3d::Unit(a)));
            }
            for (const SceneMesh &m : target.meshes)
            {
                Eigen::Vector3d lo = m.mesh->vertices.front(), hi = lo;
                for (const Eigen::Vector3d &v : m.mesh->vertices)
                {
                    lo = lo.cwiseMin(v);
                    hi = hi.cwiseMax(v);
                }
                const Eigen::Isometry3d X_OM = X_OW * m.X_WM;
                for (int c = 0; c < 8; ++c)
                    points.push_back(X_OM * Eigen::Vector3d(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(),
                                                            c & 4 ? hi.z() : lo.z()));
            }
            return points;
        }

        const SceneObject &findTarget(const std::vector<SceneObject> &objects, const std::string &target,
                                      std::size_t &index)
        {
            for (std::size_t i = 0; i < objects.size(); ++i)
                if (objects[i].id == target)
                {
                    index = i;
                    if (!objects[i].planes.empty())
                        throwError("validateGraspPhysics: target '", target, "' is a plane: it cannot be grasped");
                    if (objects[i].primitives.empty() && objects[i].meshes.empty())
                        throwError("validateGraspPhysics: target '", target, "' has no primitives or meshes");
                    for (const SceneMesh &m : objects[i].meshes)
                        if (!m.mesh || m.mesh->triangles.empty())
                            throwError("validateGraspPhysics: target '", target, "' has an empty mesh");
                    return objects[i];
                }
            std::ostringstream known;
            for (std::size_t i = 0; i < objects.size(); ++i)
                known << (i ? ", " : "") << objects[i].id;
            throwError("validateGraspPhysics: unknown target '", target, "' (known: ", known.str(), ")");
        }

        /** Roles of the hand-vector entries. */
        HandLayout handLayout(const RobotModel &model)
        {
            HandLayout h;
            const int n = model.handDof();
            h.role.assign(n, HandRole::Held);
            h.proximalOf.assign(n, -1);
            h.distalOf.assign(n, -1);
            if (model.hand().family != HandFamily::Barrett)
            {
                // a parallel jaw drives its one joint per finger; a multi-finger hand every finger joint
                for (const FingerDescription &f : model.hand().fingers)
                    for (int j : f.jointIds)
                        h.role[model.joints()[j].index] = HandRole::Proximal;
                return h;
            }
            for (int k = 0; k < n; ++k)
            {
                const RobotJoint &j = model.joints()[model.handJoints()[k]];
                if (j.mimicIndex < 0)
                    continue;
                const int leaderJoint = model.handJoints()[j.mimicIndex];
                // a mimic joint whose leader is the joint right before it in the chain is a coupled distal
                if (j.parentLink >= 0 && model.links()[j.parentLink].parentJoint == leaderJoint)
                {
                    h.role[k] = HandRole::Distal;
                    h.proximalOf[k] = j.mimicIndex;
                    h.role[j.mimicIndex] = HandRole::Proximal;
                    h.distalOf[j.mimicIndex] = k;
                }
            }
            return h;
        }

        std::string jointName(const RobotJoint &j)
        {
            return "joint:" + j.name;
        }
        std::string linkName(const RobotLink &l)
        {
            return "link:" + l.name;
        }

        std::string staticGeomName(std::size_t i, const SceneObject &object, std::size_t p)
        {
            return "static:" + std::to_string(i) + ":" + object.id + ":" + std::to_string(p);
        }
        std::string staticMeshGeomName(std::size_t i, const SceneObject &object, std::size_t k)
        {
            return "static:" + std::to_string(i) + ":" + object.id + ":mesh:" + std::to_string(k);
        }

        std::string staticPlaneGeomName(std::size_t i, const SceneObject &object, std::size_t k)
        {
            return "static:" + std::to_string(i) + ":" + object.id + ":plane:" + std::to_string(k);
        }

        Eigen::Isometry3d planeFrame(const ScenePlane &plane)
        {
            const double len = plane.coef.head<3>().norm();
            const Eigen::Vector3d nP = plane.coef.head<3>() / len;
            const Eigen::Vector3d n = plane.X_WP.linear() * nP;
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
            X.translation() = plane.X_WP * (-plane.coef[3] / len * nP);
            return X;
        }

        bool meshIsConvex(const TriangleMesh &mesh)
        {
            // every vertex on the inner side of every triangle's plane (either winding: the side is taken from the
            // first vertex off the plane), within a tolerance relative to the mesh's size; O(triangles x vertices),
            // so large meshes are refused rather than checked
            constexpr std::size_t kMaxChecked = 20000;
            if (mesh.triangles.size() > kMaxChecked)
                return false;
            Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
            for (const Eigen::Vector3d &v : mesh.vertices)
            {
                lo = lo.cwiseMin(v);
                hi = hi.cwiseMax(v);
            }
            const double tol = 1e-6 * std::max((hi - lo).norm(), 1e-9);
            for (const Eigen::Vector3i &t : mesh.triangles)
            {
                const Eigen::Vector3d a = mesh.vertices[t[0]];
                const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
                const double len = n.norm();
                if (!(len > 1e-18))
                    continue;  // a sliver: no plane of its own
                int side = 0;
                for (const Eigen::Vector3d &v : mesh.vertices)
                {
                    const double s = n.dot(v - a) / len;
                    if (std::abs(s) <= tol)
                        continue;
                    const int sv = s > 0 ? 1 : -1;
                    if (side == 0)
                        side = sv;
                    else if (sv != side)
                        return false;
                }
            }
            return true;
        }

        std::string kinematicBodyName(const std::string &id)
        {
            return "kinematic:" + id;
        }

        std::string buildXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                             const std::string &target, const PhysicsOptions &options, const ModelExtras &extras)
        {
            validateOptions(options);
            std::size_t targetIndex = 0;
            const SceneObject &obj = findTarget(objects, target, targetIndex);
            for (std::size_t i = 0; i < objects.size(); ++i)
                for (std::size_t p = 0; p < objects[i].primitives.size(); ++p)
                {
                    const auto &prim = objects[i].primitives[p];
                    prim.shape.validate("validateGraspPhysics: object '" + objects[i].id + "' primitive " +
                                        std::to_string(p));
                    if (!prim.X_WS.matrix().allFinite())
                        throwError("validateGraspPhysics: object '", objects[i].id, "' primitive ", p,
                                   ": pose is not finite");
                }

            const HandLayout layout = handLayout(model);
            // URDF meshes are simulated as their hulls' bounding boxes (conservative; MuJoCo would need mesh assets)
            const std::vector<std::vector<ResolvedCollision>> cols = resolveLinkCollisions(model);
            const std::vector<LinkMass> masses = linkMasses(model, options, cols);
            MjcfWriter w;
            const int condim = options.torsionalFriction > 0.0 ? 4 : 3;
            const std::string contact = "friction=\"" + num(options.friction) + " " + num(options.torsionalFriction) +
                                        " 0\" condim=\"" + std::to_string(condim) + "\" solref=\"" +
                                        num(options.contactTimeConstant) + " 1\"";
            // contype/conaffinity: robot 2/1, objects 1/1 -> robot-object and object-object contacts, no robot
            // self-contacts.
            const std::string robotGeom = contact + " contype=\"2\" conaffinity=\"1\" rgba=\"0.3 0.3 0.35 1\"";
            const std::string objectGeom = contact + " contype=\"1\" conaffinity=\"1\"";

            std::ostringstream world, moving;
            bool kinematicFound = extras.kinematicObject.empty();
            // static objects: primitives, convex meshes (else an error: MuJoCo would collide with the hull), planes;
            // the kinematic object's geoms go on its own body (world poses: the body starts at the origin)
            for (std::size_t i = 0; i < objects.size(); ++i)
            {
                if (i == targetIndex)
                    continue;
                const bool kinematic = !extras.kinematicObject.empty() && objects[i].id == extras.kinematicObject;
                if (kinematic)
                {
                    kinematicFound = true;
                    if (!objects[i].planes.empty())
                        throwError("physics: the moving object '", objects[i].id, "' cannot be a plane");
                }
                std::ostringstream &out = kinematic ? moving : world;
                for (std::size_t p = 0; p < objects[i].primitives.size(); ++p)
                {
                    const auto &prim = objects[i].primitives[p];
                    out << (kinematic ? "      " : "    ")
                        << w.geom(staticGeomName(i, objects[i], p), prim.shape, prim.X_WS,
                                  objectGeom + " rgba=\"0.6 0.5 0.4 1\"");
                }
                for (std::size_t k = 0; k < objects[i].meshes.size(); ++k)
                {
                    const SceneMesh &m = objects[i].meshes[k];
                    if (!m.mesh || !meshIsConvex(*m.mesh))
                        throwError("validateGraspPhysics: physics check: mesh obstacle '", objects[i].id, "' (mesh ", k,
                                   ") is not convex; MuJoCo collides with a mesh's convex hull, so non-convex mesh "
                                   "obstacles (a convex decomposition) are not supported yet (issue 14)");
                    out << (kinematic ? "      " : "    ")
                        << w.meshGeom(staticMeshGeomName(i, objects[i], k), *m.mesh, m.X_WM,
                                      objectGeom + " rgba=\"0.6 0.5 0.4 1\"");
                }
                for (std::size_t k = 0; k < objects[i].planes.size(); ++k)
                    out << (kinematic ? "      " : "    ")
                        << w.planeGeom(staticPlaneGeomName(i, objects[i], k), planeFrame(objects[i].planes[k]), 5.0,
                                       objectGeom + " rgba=\"0.6 0.5 0.4 1\"");
            }
            if (!kinematicFound)
                throwError("physics: unknown moving object '", extras.kinematicObject, "'");
            if (!extras.kinematicObject.empty())
            {
                world << "    <body name=\"" << xmlEscape(kinematicBodyName(extras.kinematicObject)) << "\">\n"
                      << "      <joint name=\"kinematic_slide\" type=\"slide\" limited=\"false\" axis=\""
                      << vec3(extras.kinematicAxis.normalized()) << "\"/>\n"
                      << "      <inertial pos=\"0 0 0\" mass=\"100\" diaginertia=\"10 10 10\"/>\n"
                      << moving.str() << "    </body>\n";
            }

            const SupportPad pad = extras.supportPad ? supportPad(objects, targetIndex) : SupportPad();
            if (pad.present)
            {
                ShapeSpec box;
                box.type = ShapeType::Box;
                box.dimensions = {2 * pad.halfSize.x(), 2 * pad.halfSize.y(), 2 * pad.halfSize.z()};
                world << "    "
                      << w.geom(pad.geomName, box, Eigen::Isometry3d(Eigen::Translation3d(pad.centre)),
                                objectGeom + " rgba=\"0.6 0.5 0.4 1\"");
            }
            // the target: a free body in the frame of its first primitive (or mesh), mass split by volume; a mesh is
            // a mesh geom of its convex hull (a non-convex target is simulated as its hull)
            {
                const Eigen::Isometry3d X_WO = targetFrame(obj);
                double total = 0.0;
                for (const auto &prim : obj.primitives)
                    total += shapeVolume(prim.shape);
                // each mesh as its convex hull: what MuJoCo collides with anyway, and a closed, consistently wound
                // surface whatever the file was (MuJoCo refuses inconsistent winding); mass from the hull's volume
                std::vector<TriangleMesh> hulls;
                std::vector<double> meshVolume;
                for (std::size_t k = 0; k < obj.meshes.size(); ++k)
                {
                    hulls.push_back(convexHullMesh(obj.meshes[k].mesh->vertices, "validateGraspPhysics: target '" +
                                                                                     target + "' mesh " +
                                                                                     std::to_string(k)));
                    meshVolume.push_back(std::max(meshSignedVolume(hulls.back()), 1e-9));
                    total += meshVolume.back();
                }
                world << "    <body name=\"object:" << xmlEscape(target) << "\" " << poseAttrs(X_WO) << ">\n";
                world << "      <freejoint name=\"object_free\"/>\n";
                for (std::size_t p = 0; p < obj.primitives.size(); ++p)
                {
                    const auto &prim = obj.primitives[p];
                    const double m = options.objectMass * shapeVolume(prim.shape) / total;
                    world << "      "
                          << w.geom("object:" + target + ":" + std::to_string(p), prim.shape,
                                    X_WO.inverse() * prim.X_WS,
                                    objectGeom + " mass=\"" + num(m) + "\" rgba=\"0.2 0.6 0.9 1\"");
                }
                for (std::size_t k = 0; k < obj.meshes.size(); ++k)
                {
                    const double m = options.objectMass * meshVolume[k] / total;
                    world << "      "
                          << w.meshGeom("object:" + target + ":mesh" + std::to_string(k), hulls[k],
                                        X_WO.inverse() * obj.meshes[k].X_WM,
                                        objectGeom + " mass=\"" + num(m) + "\" rgba=\"0.2 0.6 0.9 1\"");
                }
                world << "    </body>\n";
            }

            // the robot: one body per link, recursively
            const auto &links = model.links();
            const auto &joints = model.joints();
            std::vector<std::vector<int>> childJoints(links.size());
            int root = -1;
            for (std::size_t j = 0; j < joints.size(); ++j)
                if (joints[j].parentLink >= 0)
                    childJoints[joints[j].parentLink].push_back(static_cast<int>(j));
            for (std::size_t l = 0; l < links.size(); ++l)
                if (links[l].parentJoint < 0)
                {
                    root = static_cast<int>(l);
                    break;
                }
            if (root < 0)
                throwError("validateGraspPhysics: robot model has no root link");

            std::function<void(int, const Eigen::Isometry3d &, int)> emit = [&](int li, const Eigen::Isometry3d &X,
                                                                                 int depth) {
                const std::string ind(static_cast<std::size_t>(2 * depth + 4), ' ');
                const RobotLink &l = links[li];
                world << ind << "<body name=\"" << xmlEscape(linkName(l)) << "\" " << poseAttrs(X) << ">\n";
                if (l.parentJoint >= 0)
                {
                    const RobotJoint &j = joints[l.parentJoint];
                    if (j.type != JointType::Fixed)
                    {
                        world << ind << "  <joint name=\"" << xmlEscape(jointName(j)) << "\" type=\""
                              << (j.type == JointType::Prismatic ? "slide" : "hinge") << "\" axis=\""
                              << vec3(j.axis.normalized()) << "\"";
                        if (j.isArm)
                            world << " limited=\"false\" armature=\"" << num(kArmArmature) << "\"";
                        else
                            world << (j.type == JointType::Revolute || j.type == JointType::Prismatic
                                          ? " limited=\"true\" range=\"" + num(j.lower) + " " + num(j.upper) + "\""
                                          : std::string(" limited=\"false\""))
                                  << " armature=\"" << num(kFingerArmature) << "\" damping=\""
                                  << num(kFingerDamping + (j.type == JointType::Prismatic ? kSlideKv : 0.0))
                                  << "\"";
                        world << "/>\n";
                    }
                }
                const LinkMass &lm = masses[li];
                if (lm.mass > 0.0)
                    world << ind << "  <inertial pos=\"" << vec3(lm.com) << "\" mass=\"" << num(lm.mass)
                          << "\" diaginertia=\"" << num(lm.inertia) << " " << num(lm.inertia) << " " << num(lm.inertia)
                          << "\"/>\n";
                for (std::size_t c = 0; c < cols[li].size(); ++c)
                    world << ind << "  "
                          << w.geom("geom:" + l.name + ":" + std::to_string(c), cols[li][c].shape, cols[li][c].X_LS,
                                    robotGeom);
                for (int cj : childJoints[li])
                    emit(joints[cj].childLink, joints[cj].X_PJ, depth + 1);
                world << ind << "</body>\n";
            };
            emit(root, model.basePose(), 0);

            std::ostringstream act;
            for (int k = 0; k < model.handDof(); ++k)
            {
                const RobotJoint &j = joints[model.handJoints()[k]];
                double limit = fingerLimit(model, j, options.fingerTorque);
                if (layout.role[k] == HandRole::Distal)
                    limit = 0.5 * options.fingerTorque;
                else if (layout.role[k] == HandRole::Held)
                    limit = options.spreadTorque;
                // PD servo: force = kp ctrl - kp q - kv v, with ctrl = q_ref + (kv / kp) v_ref
                act << "    <general name=\"act:" << xmlEscape(j.name) << "\" joint=\"" << xmlEscape(jointName(j))
                    << "\" gaintype=\"fixed\" gainprm=\"" << num(handKp(j)) << "\" biastype=\"affine\" biasprm=\"0 "
                    << num(-handKp(j)) << " " << num(j.type == JointType::Prismatic ? 0.0 : -handKv(j)) << "\" forcelimited=\"true\" forcerange=\"" << num(-limit)
                    << " " << num(limit) << "\"/>\n";
            }

            std::ostringstream xml;
            xml << "<mujoco model=\"ompl_grasp_physics\">\n"
                << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>\n"
                << "  <option timestep=\"" << num(options.timestep) << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\""
                << " cone=\"elliptic\" impratio=\"" << num(options.impratio) << "\">\n"
                << "    <flag multiccd=\"enable\"/>\n"
                << "  </option>\n"
                << "  <size njmax=\"600\" nconmax=\"200\"/>\n";
            if (!w.assets().empty())
                xml << "  <asset>\n" << w.assets() << "  </asset>\n";
            xml << "  <worldbody>\n" << world.str() << "  </worldbody>\n";
            xml << "  <actuator>\n" << act.str() << "  </actuator>\n";
            if (!extras.kinematicObject.empty())  // the moving object slides along static ones (belt and frame)
                xml << "  <contact>\n    <exclude body1=\"world\" body2=\""
                    << xmlEscape(kinematicBodyName(extras.kinematicObject)) << "\"/>\n  </contact>\n";
            xml << "</mujoco>\n";
            return xml.str();
        }

        ModelPtr compileXml(const std::string &xml)
        {
            // mj_loadXML uses global parser state in MuJoCo 2.x: serialise it.
            static std::mutex mutex;
            std::lock_guard<std::mutex> lock(mutex);
            auto vfs = std::make_unique<mjVFS>();
            mj_defaultVFS(vfs.get());
            const char *fileName = "ompl_grasp_physics.xml";
            if (mj_makeEmptyFileVFS(vfs.get(), fileName, static_cast<int>(xml.size())) != 0)
                throwError("validateGraspPhysics: cannot create the MuJoCo virtual file");
            const int idx = mj_findFileVFS(vfs.get(), fileName);
            std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
            char error[1024] = {0};
            mjModel *m = mj_loadXML(fileName, vfs.get(), error, sizeof(error));
            mj_deleteVFS(vfs.get());
            if (!m)
                throwError("validateGraspPhysics: MuJoCo rejected the generated model: ", error);
            return ModelPtr(m);
        }

        /** Quintic smoothstep on [0, 1]. */
    }  // namespace physics_detail

    std::string physicsModelXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                                const std::string &target, const PhysicsOptions &options)
    {
        return physics_detail::buildXml(model, objects, target, options);
    }
}  // namespace ompl_grasp
