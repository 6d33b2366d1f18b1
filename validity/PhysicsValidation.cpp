#include "ompl_grasp/validity/PhysicsValidation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/state_spaces/IkSolver.h"

namespace ompl_grasp
{
    namespace
    {
        // ---- model constants (documented in the header where they matter to users) ----
        constexpr double kArmArmature = 2.0;      // kg m^2: heavy arm joints; the arm is driven kinematically anyway
        constexpr double kFingerArmature = 0.01;  // kg m^2: reflected inertia of a BH finger motor through its gears
        // Hand servos: force = clamp(kp (q_ref - q) + kv (v_ref - v), +-limit). Stiff, so that the fingers close at
        // the commanded speed until they meet resistance (the BH's worm drives are not backdrivable), then push
        // with the stall torque. zeta = kv / (2 sqrt(kp I)) ~ 0.5 with I ~ kFingerArmature.
        constexpr double kHandKp = 100.0;         // N m / rad
        constexpr double kHandKv = 1.0;           // N m s / rad
        constexpr double kFingerDamping = 0.05;   // N m s / rad: passive joint damping of the hand joints
        constexpr double kArmLinkDensity = 1000.0;  // kg / m^3 of the arm links' collision volume
        constexpr double kMinMovingMass = 0.02;     // kg, bodies on a movable joint without collision geometry
        constexpr double kStallSpeed = 0.2;         // rad/s: a saturated proximal slower than this has stalled
        constexpr double kWaypointStep = 0.002;     // m between IK waypoints of lift and shake
        constexpr double kMaxWaypointJump = 0.1;    // rad: larger joint change between waypoints = IK branch flip
        constexpr int kMeshSegments = 32;           // sides of the cone / truncated cone meshes
        constexpr double kLiftOffRise = 0.002;      // m the object must rise (off its support) to count as lifted off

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
            return "pos=\"" + vec3(X.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) +
                   " " + num(q.z()) + "\"";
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
                        typeAndSize =
                            "type=\"box\" size=\"" + num(d[0] / 2) + " " + num(d[1] / 2) + " " + num(d[2] / 2) + "\"";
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
                }
                return "<geom name=\"" + xmlEscape(name) + "\" " + typeAndSize + " " + poseAttrs(X) + " " + extra +
                       "/>\n";
            }

            const std::string &assets() const
            {
                return assets_;
            }

        private:
            /** Convex mesh of a (truncated) cone, base radius rb at z = -h/2, top radius rt at z = +h/2; MuJoCo takes
                the convex hull of the vertices. Returns the mesh name. */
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

        void validateOptions(const PhysicsOptions &o)
        {
            const double inf = std::numeric_limits<double>::infinity();
            checkOption(finiteIn(o.objectMass, 1e-6, inf), "objectMass", "a finite value > 0 (kg)", o.objectMass);
            checkOption(finiteIn(o.friction, 1e-6, inf), "friction", "a finite value > 0", o.friction);
            checkOption(finiteIn(o.torsionalFriction, 0.0, inf), "torsionalFriction", "a finite value >= 0 (m)",
                        o.torsionalFriction);
            checkOption(finiteIn(o.liftHeight, 1e-6, inf), "liftHeight", "a finite value > 0 (m)", o.liftHeight);
            checkOption(finiteIn(o.shakeAmplitude, 0.0, std::isfinite(o.liftHeight) ? o.liftHeight : inf),
                        "shakeAmplitude", "in [0, liftHeight] (m)", o.shakeAmplitude);
            checkOption(finiteIn(o.shakeFrequency, 1e-6, inf), "shakeFrequency", "a finite value > 0 (Hz)",
                        o.shakeFrequency);
            checkOption(finiteIn(o.shakeDuration, 0.0, inf), "shakeDuration", "a finite value >= 0 (s)",
                        o.shakeDuration);
            if (!o.shakeAxis.allFinite() || o.shakeAxis.norm() < 1e-9)
                throwError("validateGraspPhysics: options.shakeAxis must be a finite non-zero vector, got (",
                           o.shakeAxis.x(), ", ", o.shakeAxis.y(), ", ", o.shakeAxis.z(), ")");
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

        const SceneObject &findTarget(const std::vector<SceneObject> &objects, const std::string &target,
                                      std::size_t &index)
        {
            for (std::size_t i = 0; i < objects.size(); ++i)
                if (objects[i].id == target)
                {
                    index = i;
                    if (objects[i].primitives.empty())
                        throwError("validateGraspPhysics: target '", target, "' has no primitives");
                    return objects[i];
                }
            std::ostringstream known;
            for (std::size_t i = 0; i < objects.size(); ++i)
                known << (i ? ", " : "") << objects[i].id;
            throwError("validateGraspPhysics: unknown target '", target, "' (known: ", known.str(), ")");
        }

        /** Roles of the hand-vector entries. */
        enum class HandRole
        {
            Held,      // spread and other joints held at the preshape
            Proximal,  // driven toward closed, torque limited
            Distal     // follows its proximal's mimic coupling until breakaway
        };

        struct HandLayout
        {
            std::vector<HandRole> role;      // per hand-vector index
            std::vector<int> proximalOf;     // for distal entries: the proximal's hand index, else -1
            std::vector<int> distalOf;       // for proximal entries: the distal's hand index, else -1
        };

        HandLayout handLayout(const RobotModel &model)
        {
            HandLayout h;
            const int n = model.handDof();
            h.role.assign(n, HandRole::Held);
            h.proximalOf.assign(n, -1);
            h.distalOf.assign(n, -1);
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

        struct LinkMass
        {
            double mass = 0.0;
            Eigen::Vector3d com = Eigen::Vector3d::Zero();
            double inertia = 0.0;  // isotropic approximation (kg m^2)
        };

        std::vector<LinkMass> linkMasses(const RobotModel &model, const PhysicsOptions &options)
        {
            const auto &links = model.links();
            std::vector<LinkMass> out(links.size());
            double handVolume = 0.0;
            for (const auto &l : links)
                if (l.isHand)
                    for (const auto &c : l.collisions)
                        handVolume += shapeVolume(c.shape);
            for (std::size_t i = 0; i < links.size(); ++i)
            {
                const RobotLink &l = links[i];
                const bool moving = l.parentJoint >= 0 && model.joints()[l.parentJoint].type != JointType::Fixed;
                LinkMass &lm = out[i];
                double volume = 0.0;
                Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
                for (const auto &c : l.collisions)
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
                    for (const auto &c : l.collisions)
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

        std::string buildXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                             const std::string &target, const PhysicsOptions &options)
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
            const std::vector<LinkMass> masses = linkMasses(model, options);
            MjcfWriter w;
            const int condim = options.torsionalFriction > 0.0 ? 4 : 3;
            const std::string contact = "friction=\"" + num(options.friction) + " " + num(options.torsionalFriction) +
                                        " 0\" condim=\"" + std::to_string(condim) + "\" solref=\"" +
                                        num(options.contactTimeConstant) + " 1\"";
            // contype/conaffinity: robot 2/1, objects 1/1 -> robot-object and object-object contacts, no robot
            // self-contacts.
            const std::string robotGeom = contact + " contype=\"2\" conaffinity=\"1\" rgba=\"0.3 0.3 0.35 1\"";
            const std::string objectGeom = contact + " contype=\"1\" conaffinity=\"1\"";

            std::ostringstream world;
            // static objects
            for (std::size_t i = 0; i < objects.size(); ++i)
            {
                if (i == targetIndex)
                    continue;
                for (std::size_t p = 0; p < objects[i].primitives.size(); ++p)
                {
                    const auto &prim = objects[i].primitives[p];
                    world << "    "
                          << w.geom("static:" + std::to_string(i) + ":" + objects[i].id + ":" + std::to_string(p),
                                    prim.shape, prim.X_WS, objectGeom + " rgba=\"0.6 0.5 0.4 1\"");
                }
            }
            // the target: a free body in the frame of its first primitive, mass split by volume
            {
                const Eigen::Isometry3d X_WO = obj.primitives.front().X_WS;
                double total = 0.0;
                for (const auto &prim : obj.primitives)
                    total += shapeVolume(prim.shape);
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
                        world << ind << "  <joint name=\"" << xmlEscape(jointName(j)) << "\" type=\"hinge\" axis=\""
                              << vec3(j.axis.normalized()) << "\"";
                        if (j.isArm)
                            world << " limited=\"false\" armature=\"" << num(kArmArmature) << "\"";
                        else
                            world << (j.type == JointType::Revolute
                                          ? " limited=\"true\" range=\"" + num(j.lower) + " " + num(j.upper) + "\""
                                          : std::string(" limited=\"false\""))
                                  << " armature=\"" << num(kFingerArmature) << "\" damping=\"" << num(kFingerDamping)
                                  << "\"";
                        world << "/>\n";
                    }
                }
                const LinkMass &lm = masses[li];
                if (lm.mass > 0.0)
                    world << ind << "  <inertial pos=\"" << vec3(lm.com) << "\" mass=\"" << num(lm.mass)
                          << "\" diaginertia=\"" << num(lm.inertia) << " " << num(lm.inertia) << " " << num(lm.inertia)
                          << "\"/>\n";
                for (std::size_t c = 0; c < l.collisions.size(); ++c)
                    world << ind << "  "
                          << w.geom("geom:" + l.name + ":" + std::to_string(c), l.collisions[c].shape,
                                    l.collisions[c].X_LS, robotGeom);
                for (int cj : childJoints[li])
                    emit(joints[cj].childLink, joints[cj].X_PJ, depth + 1);
                world << ind << "</body>\n";
            };
            emit(root, model.basePose(), 0);

            std::ostringstream act;
            for (int k = 0; k < model.handDof(); ++k)
            {
                const RobotJoint &j = joints[model.handJoints()[k]];
                double limit = options.fingerTorque;
                if (layout.role[k] == HandRole::Distal)
                    limit = 0.5 * options.fingerTorque;
                else if (layout.role[k] == HandRole::Held)
                    limit = options.spreadTorque;
                // PD servo: force = kp ctrl - kp q - kv v, with ctrl = q_ref + (kv / kp) v_ref
                act << "    <general name=\"act:" << xmlEscape(j.name) << "\" joint=\"" << xmlEscape(jointName(j))
                    << "\" gaintype=\"fixed\" gainprm=\"" << num(kHandKp) << "\" biastype=\"affine\" biasprm=\"0 "
                    << num(-kHandKp) << " " << num(-kHandKv) << "\" forcelimited=\"true\" forcerange=\"" << num(-limit)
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
            xml << "</mujoco>\n";
            return xml.str();
        }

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

        std::unique_ptr<mjModel, ModelDeleter> compileXml(const std::string &xml)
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
            return std::unique_ptr<mjModel, ModelDeleter>(m);
        }

        /** Quintic smoothstep on [0, 1]. */
        double smooth(double s)
        {
            s = std::min(1.0, std::max(0.0, s));
            return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
        }

        /** Joint-space waypoints of the grasp frame moved along a straight line: q[i] reaches offset u[i] (m, sorted
            ascending); at() interpolates linearly and clamps to the ends. */
        struct LinePath
        {
            std::vector<double> u;
            std::vector<ArmVector> q;

            ArmVector at(double v) const
            {
                if (v <= u.front())
                    return q.front();
                if (v >= u.back())
                    return q.back();
                const std::size_t i = static_cast<std::size_t>(std::upper_bound(u.begin(), u.end(), v) - u.begin());
                const double f = (v - u[i - 1]) / (u[i] - u[i - 1]);
                return (1.0 - f) * q[i - 1] + f * q[i];
            }
        };

        /** IK waypoints (about kWaypointStep apart) of X_WG0 translated by origin + u dir for u in [uMin, uMax]
            (uMin <= 0 <= uMax), each seeded by its neighbour, outward from u = 0 where the arm is at q0. False (with
            \a reason) when IK fails or jumps to another branch. */
        bool buildLine(const RobotModel &model, RobotData &data, ompl::RNG &rng, const ArmVector &q0,
                       const Eigen::Isometry3d &X_WG0, const Eigen::Vector3d &origin, const Eigen::Vector3d &dir,
                       double uMin, double uMax, const char *what, LinePath &path, std::string &reason)
        {
            const int nNeg = static_cast<int>(std::ceil(-uMin / kWaypointStep - 1e-9));
            const int nPos = static_cast<int>(std::ceil(uMax / kWaypointStep - 1e-9));
            path.u.assign(static_cast<std::size_t>(nNeg + nPos + 1), 0.0);
            path.q.assign(path.u.size(), q0);
            IkRequest req;
            req.positionTolerance = 1e-5;
            req.orientationTolerance = 1e-4;
            req.maxIterations = 300;
            req.maxAttempts = 1;  // seeded only: a random restart would jump to another IK branch
            IkResult res;
            for (int side = 0; side < 2; ++side)
            {
                const int count = side == 0 ? nPos : nNeg;
                ArmVector prev = q0;
                for (int s = 1; s <= count; ++s)
                {
                    const int i = side == 0 ? nNeg + s : nNeg - s;
                    const double u = side == 0 ? uMax * s / count : uMin * s / count;
                    req.X_WF = X_WG0;
                    req.X_WF.translation() += origin + u * dir;
                    req.seed = &prev;
                    // aim at 1e-5 m / 1e-4 rad; accept 2e-4 m / 2e-3 rad (sub-mm jitter between waypoints)
                    const bool reached = solveIk(model, data, req, rng, res) ||
                                         (res.positionError <= 2e-4 && res.orientationError <= 2e-3);
                    const double jump = (res.q - prev).cwiseAbs().maxCoeff();
                    if (!reached || jump > kMaxWaypointJump)
                    {
                        std::ostringstream os;
                        os << what << " out of reach: IK failed " << std::setprecision(3) << u << " m along the "
                           << what << " (position error " << res.positionError << " m, orientation error "
                           << res.orientationError << " rad, joint step " << jump << " rad)";
                        reason = os.str();
                        return false;
                    }
                    path.u[static_cast<std::size_t>(i)] = u;
                    path.q[static_cast<std::size_t>(i)] = res.q;
                    prev = res.q;
                }
            }
            return true;
        }

        void checkHandVector(const RobotModel &model, const Eigen::VectorXd &q, const char *field)
        {
            if (q.size() != model.handDof())
                throwError("validateGraspPhysics: ", field, ": expected ", model.handDof(),
                           " values (hand vector), got ", q.size());
            if (!q.allFinite())
                throwError("validateGraspPhysics: ", field, ": values must be finite");
            for (int k = 0; k < model.handDof(); ++k)
            {
                const RobotJoint &j = model.joints()[model.handJoints()[k]];
                if (j.type == JointType::Revolute && (q[k] < j.lower - 1e-6 || q[k] > j.upper + 1e-6))
                    throwError("validateGraspPhysics: ", field, "[", k, "] (", j.name, ") = ", q[k], " not in [",
                               j.lower, ", ", j.upper, "]");
            }
        }

        void checkArmVector(const RobotModel &model, const ArmVector &q, const char *field)
        {
            if (!q.allFinite())
                throwError("validateGraspPhysics: ", field, ": values must be finite");
            for (int i = 0; i < kArmDof; ++i)
                if (q[i] < model.armLower()[i] - 1e-9 || q[i] > model.armUpper()[i] + 1e-9)
                    throwError("validateGraspPhysics: ", field, "[", i, "] (", model.armJointNames()[i], ") = ", q[i],
                               " not in [", model.armLower()[i], ", ", model.armUpper()[i], "]");
        }

        Eigen::Isometry3d bodyPose(const mjData *d, int body)
        {
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c)
                    X.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
            X.translation() << d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2];
            return X;
        }

        int requireId(const mjModel *m, int type, const std::string &name)
        {
            const int id = mj_name2id(m, type, name.c_str());
            if (id < 0)
                throw std::logic_error("validateGraspPhysics: generated model lacks '" + name + "'");
            return id;
        }
    }  // namespace

    std::string physicsModelXml(const RobotModel &model, const std::vector<SceneObject> &objects,
                                const std::string &target, const PhysicsOptions &options)
    {
        return buildXml(model, objects, target, options);
    }

    PhysicsResult validateGraspPhysics(const RobotModel &model, const std::vector<SceneObject> &objects,
                                       const std::string &target, const ArmVector &preGrasp, const ArmVector &grasp,
                                       const Eigen::VectorXd &preshape, const Eigen::VectorXd &closedHand,
                                       const PhysicsOptions &options)
    {
        checkArmVector(model, preGrasp, "preGrasp");
        checkArmVector(model, grasp, "grasp");
        checkHandVector(model, preshape, "preshape");
        checkHandVector(model, closedHand, "closedHand");
        const std::string xml = buildXml(model, objects, target, options);  // validates options, target, shapes
        std::size_t targetIndex = 0;
        const SceneObject &obj = findTarget(objects, target, targetIndex);

        PhysicsResult result;
        const double dt = options.timestep;
        const HandLayout layout = handLayout(model);
        const int nh = model.handDof();

        // ---- kinematic plan: approach (joint space), lift and shake (IK waypoints of the grasp frame) ----
        RobotData rd(model);
        forwardKinematics(model, rd, grasp, preshape);
        const Eigen::Isometry3d X_WG0 = rd.X_WL[model.graspFrame()];
        forwardKinematics(model, rd, preGrasp, preshape);
        const Eigen::Isometry3d X_WGpre = rd.X_WL[model.graspFrame()];
        ompl::RNG rng(1);  // solveIk needs one; with maxAttempts = 1 and a seed it draws nothing
        const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
        const Eigen::Vector3d axis = options.shakeAxis.normalized();
        const double A = options.shakeAmplitude;
        LinePath lift, shake;
        std::string planFailure;
        if (!buildLine(model, rd, rng, grasp, X_WG0, Eigen::Vector3d::Zero(), up, 0.0, options.liftHeight, "lift", lift,
                       planFailure) ||
            !buildLine(model, rd, rng, lift.q.back(), X_WG0, options.liftHeight * up, axis, -A, A, "shake", shake,
                       planFailure))
        {
            result.reason = planFailure;
            return result;
        }

        // timeline (s)
        const double T0 = options.settleTime;
        const double Ta = std::max(0.3, (X_WG0.translation() - X_WGpre.translation()).norm() / options.approachSpeed);
        const double T1 = T0 + Ta;
        std::vector<double> closeDir(nh, 1.0), closeLimit(nh, 0.0);
        double travel = 0.0;
        for (int k = 0; k < nh; ++k)
        {
            const RobotJoint &j = model.joints()[model.handJoints()[k]];
            closeDir[k] = closedHand[k] >= preshape[k] ? 1.0 : -1.0;
            const bool limited = j.type == JointType::Revolute;
            closeLimit[k] = limited ? (closeDir[k] > 0 ? j.upper : j.lower) : preshape[k] + closeDir[k] * M_PI;
        }
        for (int k = 0; k < nh; ++k)
            if (layout.role[k] == HandRole::Proximal)
            {
                double t = std::abs(closeLimit[k] - preshape[k]);
                const int dk = layout.distalOf[k];
                if (dk >= 0)
                    t += std::abs(closeLimit[dk] - preshape[dk]);
                travel = std::max(travel, t);
            }
        const double T2 = T1 + travel / options.closeSpeed + options.holdTime;
        const double T3 = T2 + options.liftDuration;
        const double T4 = T3 + options.shakeDuration;
        const double omega = 2.0 * M_PI * options.shakeFrequency;
        auto armAt = [&](double t) -> ArmVector {
            if (t <= T0)
                return preGrasp;
            if (t <= T1)
                return preGrasp + (grasp - preGrasp) * smooth((t - T0) / Ta);
            if (t <= T2)
                return grasp;
            if (t <= T3)
                return lift.at(options.liftHeight * smooth((t - T2) / options.liftDuration));
            const double s = std::min(t, T4) - T3;
            return shake.at(A * smooth(4.0 * options.shakeFrequency * s) * std::sin(omega * s));
        };

        // ---- MuJoCo model and data ----
        auto m = compileXml(xml);
        std::unique_ptr<mjData, DataDeleter> dPtr(mj_makeData(m.get()));
        mjData *d = dPtr.get();
        std::vector<int> armQ(kArmDof), armV(kArmDof), handQ(nh), handV(nh), handAct(nh);
        for (int i = 0; i < kArmDof; ++i)
        {
            const int jid = requireId(m.get(), mjOBJ_JOINT, jointName(model.joints()[model.armJoints()[i]]));
            armQ[i] = m->jnt_qposadr[jid];
            armV[i] = m->jnt_dofadr[jid];
        }
        for (int k = 0; k < nh; ++k)
        {
            const RobotJoint &j = model.joints()[model.handJoints()[k]];
            const int jid = requireId(m.get(), mjOBJ_JOINT, jointName(j));
            handQ[k] = m->jnt_qposadr[jid];
            handV[k] = m->jnt_dofadr[jid];
            handAct[k] = requireId(m.get(), mjOBJ_ACTUATOR, "act:" + j.name);
        }
        const int objBody = requireId(m.get(), mjOBJ_BODY, "object:" + target);
        const int objFree = requireId(m.get(), mjOBJ_JOINT, "object_free");
        const int gfBody = requireId(m.get(), mjOBJ_BODY, linkName(model.links()[model.graspFrame()]));
        std::vector<char> handBody(static_cast<std::size_t>(m->nbody), 0);
        for (const auto &l : model.links())
            if (l.isHand)
                handBody[static_cast<std::size_t>(requireId(m.get(), mjOBJ_BODY, linkName(l)))] = 1;
        std::map<int, std::string> staticOwner;  // static geom id -> scene object id
        for (std::size_t i = 0; i < objects.size(); ++i)
            if (i != targetIndex)
                for (std::size_t p = 0; p < objects[i].primitives.size(); ++p)
                {
                    const std::string name =
                        "static:" + std::to_string(i) + ":" + objects[i].id + ":" + std::to_string(p);
                    staticOwner[requireId(m.get(), mjOBJ_GEOM, name)] = objects[i].id;
                }

        // characteristic points of the object in its frame O (origin, +- half extents of each primitive)
        std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
        {
            const Eigen::Isometry3d X_OW = obj.primitives.front().X_WS.inverse();
            for (const auto &prim : obj.primitives)
            {
                const Eigen::Isometry3d X_OS = X_OW * prim.X_WS;
                const Eigen::Vector3d e = shapeHalfExtents(prim.shape);
                for (int a = 0; a < 3; ++a)
                    for (int sgn = -1; sgn <= 1; sgn += 2)
                        points.push_back(X_OS * (sgn * e[a] * Eigen::Vector3d::Unit(a)));
            }
        }

        // initial state: arm at the pre-grasp, hand at the preshape, object as in the scene
        for (int i = 0; i < kArmDof; ++i)
            d->qpos[armQ[i]] = preGrasp[i];
        for (int k = 0; k < nh; ++k)
        {
            d->qpos[handQ[k]] = preshape[k];
            d->ctrl[handAct[k]] = preshape[k];
        }
        mj_forward(m.get(), d);
        {
            // the generated model must reproduce the library's kinematics (every link, hand at the preshape)
            forwardKinematics(model, rd, preGrasp, preshape);
            for (std::size_t l = 0; l < model.links().size(); ++l)
            {
                const Eigen::Isometry3d X = bodyPose(d, requireId(m.get(), mjOBJ_BODY, linkName(model.links()[l])));
                if ((X.translation() - rd.X_WL[l].translation()).norm() > 1e-6 ||
                    (X.linear() - rd.X_WL[l].linear()).norm() > 1e-6)
                    throw std::logic_error("validateGraspPhysics: MuJoCo pose of link " + model.links()[l].name +
                                           " differs from forwardKinematics");
            }
        }
        // lift the object out of any initial penetration of its support (scenes may let objects sink in)
        for (int iter = 0; iter < 3; ++iter)
        {
            double pen = 0.0;
            for (int c = 0; c < d->ncon; ++c)
            {
                const mjContact &con = d->contact[c];
                const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
                if ((b1 == objBody && b2 == 0) || (b2 == objBody && b1 == 0))
                    pen = std::max(pen, -con.dist);
            }
            if (pen < 1e-4)
                break;
            d->qpos[m->jnt_qposadr[objFree] + 2] += pen;
            mj_forward(m.get(), d);
        }

        // ---- simulate ----
        std::vector<mjtNum> acc(static_cast<std::size_t>(m->nv), 0.0), macc(static_cast<std::size_t>(m->nv), 0.0);
        std::vector<char> brokenAway(nh, 0);
        std::vector<double> distalStart(nh, 0.0), distalStartTime(nh, 0.0), distalRef(nh, 0.0), lockRef(nh, 0.0);
        for (int h = 0; h < nh; ++h)
            distalRef[h] = preshape[h];
        // PD servo reference (position, velocity) -> ctrl of the affine actuator
        auto setServo = [&](int h, double ref, double vref) { d->ctrl[handAct[h]] = ref + kHandKv / kHandKp * vref; };
        bool referenceSet = false, liftedOff = false, retouched = false;
        bool unstable = false, lost = false, overflow = false;
        Eigen::Isometry3d X_GOref = Eigen::Isometry3d::Identity();
        double zRef = 0.0, maxRise = 0.0, maxDrift = 0.0, retouchTime = 0.0;
        std::string retouchId;
        const long nSteps = static_cast<long>(std::ceil(T4 / dt - 1e-9));
        ArmVector qPrev = armAt(0.0), qCur = qPrev;
        double t = 0.0;
        long k = 0;
        for (; k <= nSteps; ++k)
        {
            t = k * dt;
            const ArmVector qNext = armAt(t + dt);
            for (int i = 0; i < kArmDof; ++i)
            {
                d->qpos[armQ[i]] = qCur[i];
                d->qvel[armV[i]] = (qCur[i] - qPrev[i]) / dt;
            }
            mj_step1(m.get(), d);

            // -- observe (state at time t) --
            const bool takeReference = !referenceSet && t >= T2 - 1e-9;
            int supportGeom = -1;
            std::set<int> handTouch;  // filled once, at the reference
            for (int c = 0; c < d->ncon; ++c)
            {
                const mjContact &con = d->contact[c];
                const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
                if (b1 != objBody && b2 != objBody)
                    continue;
                const int other = b1 == objBody ? con.geom2 : con.geom1;
                const int ob = m->geom_bodyid[other];
                if (ob == 0)
                    supportGeom = other;
                else if (takeReference && handBody[static_cast<std::size_t>(ob)])
                    handTouch.insert(ob);
            }
            const bool support = supportGeom >= 0;
            const Eigen::Isometry3d X_WO = bodyPose(d, objBody);
            const Eigen::Isometry3d X_WG = bodyPose(d, gfBody);
            if (takeReference)
            {
                referenceSet = true;
                X_GOref = X_WG.inverse() * X_WO;
                zRef = X_WO.translation().z();
                result.handContacts = static_cast<int>(handTouch.size());
                result.closedHand.resize(nh);
                for (int h = 0; h < nh; ++h)
                    result.closedHand[h] = d->qpos[handQ[h]];
            }
            if (referenceSet)
            {
                const Eigen::Isometry3d X_GO = X_WG.inverse() * X_WO;
                for (const auto &p : points)
                    maxDrift = std::max(maxDrift, (X_GO * p - X_GOref * p).norm());
                maxRise = std::max(maxRise, X_WO.translation().z() - zRef);
                if (!liftedOff && !support && X_WO.translation().z() - zRef > kLiftOffRise)
                    liftedOff = true;
                if (liftedOff && support)
                {
                    retouched = true;
                    retouchTime = t;
                    const auto it = staticOwner.find(supportGeom);
                    retouchId = it != staticOwner.end() ? it->second : "world";
                    break;
                }
                if (maxDrift > std::max(0.1, 5.0 * options.maxDrift))
                {
                    lost = true;
                    break;
                }
            }
            if (k == nSteps)
                break;

            // -- control --
            std::fill(acc.begin(), acc.end(), 0.0);
            for (int i = 0; i < kArmDof; ++i)
                acc[armV[i]] = (qNext[i] - 2.0 * qCur[i] + qPrev[i]) / (dt * dt);
            mj_mulM(m.get(), d, macc.data(), acc.data());
            std::fill(d->qfrc_applied, d->qfrc_applied + m->nv, 0.0);
            for (int i = 0; i < kArmDof; ++i)
                d->qfrc_applied[armV[i]] = d->qfrc_bias[armV[i]] + macc[armV[i]];
            const double tc = t - T1;  // time since the close started
            for (int h = 0; h < nh; ++h)
            {
                if (layout.role[h] == HandRole::Held || tc < 0.0)
                {
                    setServo(h, preshape[h], 0.0);
                    continue;
                }
                if (layout.role[h] != HandRole::Proximal)
                    continue;
                // proximal: ramp toward the closing limit at closeSpeed; after breakaway either locked where it
                // stalled or still pushing (options.lockProximalOnBreakaway)
                const double lim = closeLimit[h];
                const double q = d->qpos[handQ[h]], qd = d->qvel[handV[h]];
                const int dh = layout.distalOf[h];
                const bool saturated = std::abs(d->actuator_force[handAct[h]]) >= 0.95 * options.fingerTorque;
                if (!brokenAway[h] && ((saturated && std::abs(qd) < kStallSpeed) || std::abs(q - lim) < 0.01))
                {
                    brokenAway[h] = 1;  // TorqueSwitch: the distal goes on alone
                    // the worm drive keeps the stall preload: hold the servo error (force ~ fingerTorque)
                    lockRef[h] = q + d->actuator_force[handAct[h]] / kHandKp;
                    if (options.lockProximalOnBreakaway)
                    {
                        m->actuator_forcerange[2 * handAct[h]] = -options.spreadTorque;
                        m->actuator_forcerange[2 * handAct[h] + 1] = options.spreadTorque;
                    }
                    if (dh >= 0)
                    {
                        distalStart[dh] = distalRef[dh];
                        distalStartTime[dh] = t;
                    }
                }
                if (brokenAway[h] && options.lockProximalOnBreakaway)
                    setServo(h, lockRef[h], 0.0);
                else
                {
                    double ref = preshape[h] + closeDir[h] * options.closeSpeed * tc;
                    double vref = closeDir[h] * options.closeSpeed;
                    if ((ref - lim) * closeDir[h] >= 0.0)
                    {
                        ref = lim;
                        vref = 0.0;
                    }
                    setServo(h, ref, vref);
                }
                if (dh < 0)
                    continue;
                // distal: coupled to the proximal until breakaway, then its own ramp
                const RobotJoint &dj = model.joints()[model.handJoints()[dh]];
                double dref, dvref;
                if (!brokenAway[h])
                {
                    dref = dj.mimicMultiplier * q + dj.mimicOffset;
                    dvref = dj.mimicMultiplier * qd;
                }
                else
                {
                    dref = distalStart[dh] + closeDir[dh] * options.closeSpeed * (t - distalStartTime[dh]);
                    dvref = closeDir[dh] * options.closeSpeed;
                }
                const double dlim = closeLimit[dh];
                if ((dref - dlim) * closeDir[dh] >= 0.0)
                {
                    dref = dlim;
                    dvref = 0.0;
                }
                if (dj.type == JointType::Revolute)
                    dref = std::min(std::max(dref, dj.lower), dj.upper);
                distalRef[dh] = dref;
                setServo(dh, dref, dvref);
            }

            mj_step2(m.get(), d);
            if (d->warning[mjWARN_BADQACC].number > 0 || d->warning[mjWARN_BADQVEL].number > 0 ||
                d->warning[mjWARN_BADQPOS].number > 0)
            {
                unstable = true;
                break;
            }
            if (d->warning[mjWARN_CONTACTFULL].number > 0 || d->warning[mjWARN_CNSTRFULL].number > 0)
            {
                overflow = true;
                break;
            }
            qPrev = qCur;
            qCur = qNext;
        }

        // ---- verdict ----
        result.simulatedTime = t;
        result.drift = maxDrift;
        result.lifted = liftedOff && maxRise >= 0.5 * options.liftHeight;
        std::ostringstream why;
        why << std::setprecision(3);
        if (unstable)
            why << "simulation became unstable at t = " << t << " s";
        else if (overflow)
            why << "simulation ran out of contact / constraint capacity at t = " << t << " s";
        else if (!liftedOff)
            why << "the object never left its support: the hand did not pick it up (" << result.handContacts
                << " hand links touched it after the close)";
        else if (retouched)
            why << "the object touched '" << retouchId << "' again at t = " << retouchTime << " s (lift started at "
                << T2 << " s): it slipped out of the hand";
        else if (lost)
            why << "the object was lost: drift exceeded " << std::max(0.1, 5.0 * options.maxDrift) << " m at t = " << t
                << " s";
        else if (!result.lifted)
            why << "the object rose only " << maxRise << " m of the " << options.liftHeight << " m lift";
        else if (maxDrift > options.maxDrift)
            why << "the object drifted " << maxDrift << " m in the hand (limit " << options.maxDrift << " m)";
        result.reason = why.str();
        result.pass = result.reason.empty();
        return result;
    }
}  // namespace ompl_grasp
