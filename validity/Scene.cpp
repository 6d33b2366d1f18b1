/* ompl_grasp: the scene reader (MoveIt PlanningScene YAML with the ompl_grasp block, loadScene / parseScene); the
   writer, sceneToYaml, is SceneWriter.cpp. */
#include "ompl_grasp/validity/Scene.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "ompl_grasp/Error.h"
#include "SceneInternal.h"

namespace ompl_grasp
{
    namespace
    {
        /// Largest accepted deviation of a quaternion's norm from 1 (the quaternion is then normalised).
        constexpr double kQuaternionNormTolerance = 1e-3;
        /// Arm configurations have one value per arm joint: 6 or 7 (GraspProblem checks the robot's count).
        constexpr std::size_t kMinArmValues = 6, kMaxArmValues = 7;
        using scene_detail::kWorldFrame;

        constexpr ShapeType kAllShapeTypes[] = {ShapeType::Box,       ShapeType::Sphere,   ShapeType::Cylinder,
                                                ShapeType::Cone,      ShapeType::Ellipsoid, ShapeType::Capsule,
                                                ShapeType::TruncatedCone};

        std::string indexed(const std::string &path, std::size_t i)
        {
            return path + "[" + std::to_string(i) + "]";
        }

        std::string knownShapeNames()
        {
            std::string names;
            for (ShapeType t : kAllShapeTypes)
                names += std::string(names.empty() ? "" : ", ") + shapeTypeName(t);
            return names;
        }

        std::string joined(const std::vector<std::string> &items)
        {
            std::string out;
            for (const auto &s : items)
                out += (out.empty() ? "" : ", ") + s;
            return out;
        }

        std::string knownIds(const std::vector<SceneObject> &objects)
        {
            std::vector<std::string> ids;
            ids.reserve(objects.size());
            for (const auto &o : objects)
                ids.push_back(o.id);
            return ids.empty() ? std::string("none") : joined(ids);
        }

        /// True if \a node exists and is not null (works on missing map entries, unlike node.Type()).
        bool present(const YAML::Node &node)
        {
            return node.IsDefined() && !node.IsNull();
        }

        /// Short description of a node for "expected X, got Y" messages.
        std::string describe(const YAML::Node &node)
        {
            if (!node.IsDefined())  // also a missing map entry ("zombie" node, whose Type() throws)
                return "nothing (missing)";
            switch (node.Type())
            {
                case YAML::NodeType::Undefined:
                    return "nothing (missing)";
                case YAML::NodeType::Null:
                    return "null";
                case YAML::NodeType::Scalar:
                    return "'" + node.Scalar() + "'";
                case YAML::NodeType::Sequence:
                    return "a sequence";
                case YAML::NodeType::Map:
                    return "a map";
            }
            return "an unknown node";
        }

        /// Reads the scene document, prefixing every error with the source name and the field path.
        class SceneReader
        {
        public:
            SceneReader(std::string source, std::string baseDir) : source_(std::move(source)), baseDir_(std::move(baseDir))
            {
            }

            Scene read(const YAML::Node &root) const
            {
                Scene scene;
                scene.source = source_;
                if (!present(root))
                    fail("world", "missing (empty document)");
                if (!root.IsMap())
                    fail("top level", "expected a map with a 'world' key, got ", describe(root));
                checkKeys(root, "top level",
                          {"world", "ompl_grasp", "name", "robot_state", "robot_model_name", "fixed_frame_transforms",
                           "allowed_collision_matrix", "link_padding", "link_scale", "object_colors", "is_diff"});

                const YAML::Node world = root["world"];
                requireMap(world, "world");
                checkKeys(world, "world", {"collision_objects", "octomap"});
                if (present(world["octomap"]))
                    fail("world.octomap", "octomaps are not supported (primitives, meshes and planes are)");

                const YAML::Node objects = world["collision_objects"];
                const std::string objectsPath = "world.collision_objects";
                requireSequence(objects, objectsPath);

                std::map<std::string, std::size_t> firstIndex;
                for (std::size_t i = 0; i < objects.size(); ++i)
                {
                    const std::string path = indexed(objectsPath, i);
                    SceneObject object = readObject(objects[i], path);
                    const auto inserted = firstIndex.emplace(object.id, i);
                    if (!inserted.second)
                        fail(path + ".id", "duplicate id '", object.id, "' (first used by ",
                             indexed(objectsPath, inserted.first->second), ")");
                    scene.objects.push_back(std::move(object));
                }

                if (present(root["ompl_grasp"]))
                    readProblemBlock(root["ompl_grasp"], scene);
                return scene;
            }

        private:
            template <typename... Parts>
            [[noreturn]] void fail(const std::string &path, Parts &&...parts) const
            {
                throwError(source_, ": ", path, ": ", std::forward<Parts>(parts)...);
            }

            /// Rejects keys not in \a allowed (catches typos) and repeated keys (yaml-cpp keeps the first).
            void checkKeys(const YAML::Node &map, const std::string &path,
                           std::initializer_list<const char *> allowed) const
            {
                std::vector<std::string> seen;
                for (auto it = map.begin(); it != map.end(); ++it)
                {
                    const std::string key = it->first.IsScalar() ? it->first.Scalar() : describe(it->first);
                    if (std::find(seen.begin(), seen.end(), key) != seen.end())
                        fail(path, "duplicate key '", key, "'");
                    seen.push_back(key);
                    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                                   [&key](const char *a) { return key == a; });
                    if (!known)
                    {
                        std::vector<std::string> names(allowed.begin(), allowed.end());
                        fail(path, "unknown key '", key, "' (allowed: ", joined(names), ")");
                    }
                }
            }

            void requireMap(const YAML::Node &node, const std::string &path) const
            {
                if (!present(node))
                    fail(path, "missing");
                if (!node.IsMap())
                    fail(path, "expected a map, got ", describe(node));
            }

            void requireSequence(const YAML::Node &node, const std::string &path,
                                 const char *what = "a sequence") const
            {
                if (!present(node))
                    fail(path, "missing");
                if (!node.IsSequence())
                    fail(path, "expected ", what, ", got ", describe(node));
            }

            std::string readString(const YAML::Node &node, const std::string &path) const
            {
                if (!present(node))
                    fail(path, "missing");
                if (!node.IsScalar())
                    fail(path, "expected a string, got ", describe(node));
                if (node.Scalar().empty())
                    fail(path, "must not be empty");
                return node.Scalar();
            }

            double readNumber(const YAML::Node &node, const std::string &path) const
            {
                if (node.IsDefined() && node.IsScalar())
                {
                    try
                    {
                        return node.as<double>();
                    }
                    catch (const YAML::Exception &)
                    {
                    }
                }
                fail(path, "expected a number, got ", describe(node));
            }

            double readFinite(const YAML::Node &node, const std::string &path) const
            {
                const double v = readNumber(node, path);
                if (!std::isfinite(v))
                    fail(path, "must be finite, got ", v);
                return v;
            }

            std::vector<double> readNumbers(const YAML::Node &node, const std::string &path) const
            {
                requireSequence(node, path, "a sequence of numbers");
                std::vector<double> values;
                values.reserve(node.size());
                for (std::size_t i = 0; i < node.size(); ++i)
                    values.push_back(readNumber(node[i], indexed(path, i)));
                return values;
            }

            /// A sequence of exactly \a count finite numbers.
            std::vector<double> readFiniteNumbers(const YAML::Node &node, const std::string &path, std::size_t count,
                                                  const char *meaning) const
            {
                std::vector<double> values = readNumbers(node, path);
                if (values.size() != count)
                    fail(path, "expected ", count, " values ", meaning, ", got ", values.size());
                for (std::size_t i = 0; i < count; ++i)
                    if (!std::isfinite(values[i]))
                        fail(indexed(path, i), "must be finite, got ", values[i]);
                return values;
            }

            /// An arm configuration: kMinArmValues to kMaxArmValues finite numbers (rad).
            std::vector<double> readArmValues(const YAML::Node &node, const std::string &path) const
            {
                std::vector<double> values = readNumbers(node, path);
                if (values.size() < kMinArmValues || values.size() > kMaxArmValues)
                    fail(path, "expected ", kMinArmValues, " to ", kMaxArmValues, " values (one per arm joint), got ",
                         values.size());
                for (std::size_t i = 0; i < values.size(); ++i)
                    if (!std::isfinite(values[i]))
                        fail(indexed(path, i), "must be finite, got ", values[i]);
                return values;
            }

            /// [v0, v1, ...] or a map with the given component keys (ROS message style).
            std::vector<double> readComponents(const YAML::Node &node, const std::string &path,
                                               std::initializer_list<const char *> keys, const char *meaning) const
            {
                if (!node.IsDefined() || !node.IsMap())
                    return readFiniteNumbers(node, path, keys.size(), meaning);
                checkKeys(node, path, keys);
                std::vector<double> values;
                for (const char *k : keys)
                    values.push_back(readFinite(node[k], path + "." + k));
                return values;
            }

            Eigen::Isometry3d readPose(const YAML::Node &node, const std::string &path) const
            {
                requireMap(node, path);
                checkKeys(node, path, {"position", "orientation"});
                const std::vector<double> p =
                    readComponents(node["position"], path + ".position", {"x", "y", "z"}, "[x, y, z]");
                const std::string qPath = path + ".orientation";
                const std::vector<double> q =
                    readComponents(node["orientation"], qPath, {"x", "y", "z", "w"}, "[x, y, z, w]");
                Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
                const double norm = quat.norm();
                if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
                {
                    std::ostringstream os;  // readable precision for the norm
                    os << norm;
                    fail(qPath, "non-unit quaternion, norm ", os.str(), " (must be within ",
                         kQuaternionNormTolerance, " of 1)");
                }
                quat.normalize();
                Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                X.linear() = quat.toRotationMatrix();
                X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
                return X;
            }

            void checkFrame(const YAML::Node &header, const std::string &path) const
            {
                if (!present(header))
                    return;  // no header: the world frame
                requireMap(header, path);
                checkKeys(header, path, {"frame_id", "stamp", "seq"});
                const YAML::Node frame = header["frame_id"];
                if (!present(frame))
                    return;  // no frame_id: the world frame
                const std::string frameId = frame.IsScalar() ? frame.Scalar() : describe(frame);
                if (frameId != kWorldFrame)
                    fail(path + ".frame_id", "unknown frame '", frameId, "' (only '", kWorldFrame,
                         "', the world frame, is supported)");
            }

            ScenePrimitive readPrimitive(const YAML::Node &node, const std::string &path) const
            {
                requireMap(node, path);
                checkKeys(node, path, {"type", "dimensions", "vertices"});
                ScenePrimitive primitive;
                const std::string typeName = readString(node["type"], path + ".type");
                if (!shapeTypeFromName(typeName, primitive.shape.type))
                    fail(path + ".type", "unknown primitive type '", typeName, "' (known: ", knownShapeNames(), ")");
                if (primitive.shape.type == ShapeType::ConvexPolyhedron)
                {
                    // our extension: the points whose convex hull is the object ([x, y, z] or {x, y, z} each)
                    const std::string vPath = path + ".vertices";
                    if (present(node["dimensions"]))
                        fail(path + ".dimensions", "a convex_polyhedron takes vertices, not dimensions");
                    const YAML::Node vertices = node["vertices"];
                    requireSequence(vertices, vPath, "a sequence of [x, y, z] points");
                    if (vertices.size() > kMaxPolyhedronVertices)
                        fail(vPath, vertices.size(), " vertices, more than the limit of ", kMaxPolyhedronVertices);
                    for (std::size_t i = 0; i < vertices.size(); ++i)
                    {
                        const std::vector<double> c =
                            readComponents(vertices[i], indexed(vPath, i), {"x", "y", "z"}, "[x, y, z]");
                        primitive.shape.vertices.emplace_back(c[0], c[1], c[2]);
                    }
                    primitive.shape.validate(source_ + ": " + vPath);
                    return primitive;
                }
                if (present(node["vertices"]))
                    fail(path + ".vertices", "only a convex_polyhedron takes vertices (a ", typeName,
                         " takes dimensions)");
                const std::string dimsPath = path + ".dimensions";
                primitive.shape.dimensions = readNumbers(node["dimensions"], dimsPath);
                primitive.shape.validate(source_ + ": " + dimsPath);
                return primitive;
            }

            SceneObject readObject(const YAML::Node &node, const std::string &path) const
            {
                requireMap(node, path);
                checkKeys(node, path,
                          {"header", "id", "pose", "type", "primitives", "primitive_poses", "meshes", "mesh_poses",
                           "planes", "plane_poses", "subframe_names", "subframe_poses", "operation"});
                SceneObject object;
                object.id = readString(node["id"], path + ".id");
                checkFrame(node["header"], path + ".header");
                const YAML::Node operation = node["operation"];
                if (present(operation))
                {
                    const std::string op = operation.IsScalar() ? operation.Scalar() : describe(operation);
                    if (op != "0" && op != "add" && op != "ADD")
                        fail(path + ".operation", "only 'add' (0) is supported, got '", op, "'");
                }

                // MoveIt >= 1.1: primitive poses are relative to the object pose, if there is one.
                Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
                if (present(node["pose"]))
                    X_WO = readPose(node["pose"], path + ".pose");

                const std::size_t primitiveCount = countShapes(node, "primitives", "primitive_poses", "primitive", path);
                const std::size_t meshCount = countShapes(node, "meshes", "mesh_poses", "mesh", path);
                const std::size_t planeCount = countShapes(node, "planes", "plane_poses", "plane", path);
                if (primitiveCount + meshCount + planeCount == 0)
                    fail(path, "must contain at least one primitive, mesh or plane (primitives, meshes, planes)");
                for (std::size_t j = 0; j < primitiveCount; ++j)
                {
                    ScenePrimitive primitive = readPrimitive(node["primitives"][j], indexed(path + ".primitives", j));
                    primitive.X_WS = X_WO * readPose(node["primitive_poses"][j], indexed(path + ".primitive_poses", j));
                    object.primitives.push_back(std::move(primitive));
                }
                for (std::size_t j = 0; j < meshCount; ++j)
                {
                    SceneMesh mesh = readMesh(node["meshes"][j], indexed(path + ".meshes", j));
                    mesh.X_WM = X_WO * readPose(node["mesh_poses"][j], indexed(path + ".mesh_poses", j));
                    object.meshes.push_back(std::move(mesh));
                }
                for (std::size_t j = 0; j < planeCount; ++j)
                {
                    ScenePlane plane = readPlane(node["planes"][j], indexed(path + ".planes", j));
                    plane.X_WP = X_WO * readPose(node["plane_poses"][j], indexed(path + ".plane_poses", j));
                    object.planes.push_back(plane);
                }
                return object;
            }

            /// Number of shapes under \a key (absent or empty: 0), checking that \a posesKey has one pose each.
            std::size_t countShapes(const YAML::Node &node, const char *key, const char *posesKey,
                                    const char *singular, const std::string &path) const
            {
                const YAML::Node shapes = node[key];
                const YAML::Node poses = node[posesKey];
                const std::string shapesPath = path + "." + key;
                const std::string posesPath = path + "." + posesKey;
                std::size_t n = 0;
                if (present(shapes))
                {
                    requireSequence(shapes, shapesPath);
                    n = shapes.size();
                }
                std::size_t m = 0;
                if (present(poses))
                {
                    requireSequence(poses, posesPath);
                    m = poses.size();
                }
                // an empty list (MoveIt writes them) counts as absent
                if (n > 0 && !present(poses))
                    fail(posesPath, "missing");
                if (m > 0 && !present(shapes))
                    fail(shapesPath, "missing");
                if (n != m)
                    fail(posesPath, "expected ", n, " poses (one per ", singular, "), got ", m);
                return n;
            }

            int readIndex(const YAML::Node &node, const std::string &path) const
            {
                const double v = readFinite(node, path);
                if (v != std::floor(v) || v < 0 || v > 2147483647.0)
                    fail(path, "expected a vertex index (integer >= 0), got ", v);
                return static_cast<int>(v);
            }

            /// MoveIt's inline shape_msgs/Mesh ({vertices, triangles}) or our {mesh_file, scale}.
            SceneMesh readMesh(const YAML::Node &node, const std::string &path) const
            {
                requireMap(node, path);
                checkKeys(node, path, {"vertices", "triangles", "mesh_file", "points_file", "scale"});
                SceneMesh out;
                const bool points = present(node["points_file"]);
                const bool file = present(node["mesh_file"]) || points;
                if (file)
                {
                    if (present(node["vertices"]) || present(node["triangles"]) ||
                        (points && present(node["mesh_file"])))
                        fail(path, "give one of mesh_file, points_file, or vertices and triangles");
                    if (present(node["scale"]))
                    {
                        const std::vector<double> s =
                            readFiniteNumbers(node["scale"], path + ".scale", 3, "[sx, sy, sz]");
                        out.scale = Eigen::Vector3d(s[0], s[1], s[2]);
                        if (!(out.scale.minCoeff() > 0.0))
                            fail(path + ".scale", "every component must be > 0, got [", s[0], ", ", s[1], ", ", s[2],
                                 "]");
                    }
                    const std::string key = points ? "points_file" : "mesh_file";
                    const std::string name = readString(node[key], path + "." + key);
                    std::filesystem::path p(name);
                    if (p.is_relative() && !baseDir_.empty())
                        p = std::filesystem::path(baseDir_) / p;
                    out.sourceFile = p.lexically_normal().string();
                    try
                    {
                        if (points)
                        {
                            // a point cloud's collision geometry is the convex hull of its (scaled) points
                            PointCloud cloud = loadPointCloudFile(out.sourceFile);
                            for (Eigen::Vector3d &q : cloud.points)
                                q = q.cwiseProduct(out.scale);
                            out.mesh = std::make_shared<const TriangleMesh>(
                                cleanMesh(convexHullMesh(cloud.points, out.sourceFile), out.sourceFile));
                            out.convexHull = true;
                        }
                        else
                            out.mesh = std::make_shared<const TriangleMesh>(loadMeshFile(out.sourceFile, out.scale));
                    }
                    catch (const Error &e)
                    {
                        fail(path + "." + key, e.what());
                    }
                    return out;
                }
                if (present(node["scale"]))
                    fail(path + ".scale", "only allowed with mesh_file or points_file");
                const YAML::Node vertices = node["vertices"];
                const YAML::Node triangles = node["triangles"];
                requireSequence(vertices, path + ".vertices");
                requireSequence(triangles, path + ".triangles");
                if (triangles.size() > kMaxMeshTriangles)
                    fail(path + ".triangles", triangles.size(), " triangles, more than the limit ", kMaxMeshTriangles);
                TriangleMesh mesh;
                mesh.vertices.reserve(vertices.size());
                for (std::size_t i = 0; i < vertices.size(); ++i)
                {
                    const std::vector<double> v =
                        readComponents(vertices[i], indexed(path + ".vertices", i), {"x", "y", "z"}, "[x, y, z]");
                    mesh.vertices.emplace_back(v[0], v[1], v[2]);
                }
                mesh.triangles.reserve(triangles.size());
                for (std::size_t t = 0; t < triangles.size(); ++t)
                {
                    const std::string tPath = indexed(path + ".triangles", t);
                    YAML::Node indices = triangles[t];
                    std::string iPath = tPath;
                    if (indices.IsDefined() && indices.IsMap())
                    {
                        checkKeys(indices, tPath, {"vertex_indices"});
                        indices = indices["vertex_indices"];
                        iPath = tPath + ".vertex_indices";
                    }
                    requireSequence(indices, iPath, "a sequence of 3 vertex indices");
                    if (indices.size() != 3)
                        fail(iPath, "expected 3 vertex indices, got ", indices.size());
                    Eigen::Vector3i tri;
                    for (int k = 0; k < 3; ++k)
                    {
                        tri[k] = readIndex(indices[k], indexed(iPath, k));
                        if (tri[k] >= static_cast<int>(vertices.size()))
                            fail(indexed(iPath, k), "vertex index ", tri[k], " out of range (", vertices.size(),
                                 " vertices)");
                    }
                    mesh.triangles.push_back(tri);
                }
                out.mesh = std::make_shared<const TriangleMesh>(cleanMesh(std::move(mesh), source_ + ": " + path));
                return out;
            }

            /// MoveIt's shape_msgs/Plane {coef: [a, b, c, d]}, normalised to a unit normal.
            ScenePlane readPlane(const YAML::Node &node, const std::string &path) const
            {
                requireMap(node, path);
                checkKeys(node, path, {"coef"});
                const std::vector<double> c = readFiniteNumbers(node["coef"], path + ".coef", 4, "[a, b, c, d]");
                ScenePlane plane;
                plane.coef = Eigen::Vector4d(c[0], c[1], c[2], c[3]);
                const double n = plane.coef.head<3>().norm();
                if (!(n > 1e-12))
                    fail(path + ".coef", "the normal (a, b, c) must not be zero");
                plane.coef /= n;
                return plane;
            }

            void readProblemBlock(const YAML::Node &block, Scene &scene) const
            {
                const std::string path = "ompl_grasp";
                requireMap(block, path);
                checkKeys(block, path,
                          {"base_pose", "hand_yaw", "target", "start", "robots", "target_motion", "conveyor"});
                if (block["target_motion"].IsDefined())
                {
                    const std::string mp = path + ".target_motion";
                    requireMap(block["target_motion"], mp);
                    checkKeys(block["target_motion"], mp, {"linear_velocity"});
                    if (!block["target_motion"]["linear_velocity"].IsDefined())
                        fail(mp, "missing linear_velocity [vx, vy, vz] (m/s)");
                    const std::vector<double> v = readFiniteNumbers(block["target_motion"]["linear_velocity"],
                                                                    mp + ".linear_velocity", 3, "[vx, vy, vz] (m/s)");
                    const Eigen::Vector3d velocity(v[0], v[1], v[2]);
                    if (velocity.norm() > kMaxTargetSpeed)
                        fail(mp + ".linear_velocity", "speed ", velocity.norm(), " m/s exceeds the maximum ",
                             kMaxTargetSpeed, " m/s");
                    scene.targetVelocity = velocity;
                }
                if (block["robots"].IsDefined())
                {
                    requireMap(block["robots"], path + ".robots");
                    for (const auto &kv : block["robots"])
                    {
                        const std::string name = kv.first.as<std::string>();
                        const std::string rp = path + ".robots." + name;
                        const YAML::Node &r = kv.second;
                        requireMap(r, rp);
                        checkKeys(r, rp, {"base_pose", "hand_yaw", "start"});
                        RobotPlacement placement;
                        if (r["base_pose"].IsDefined())
                        {
                            const std::vector<double> v =
                                readFiniteNumbers(r["base_pose"], rp + ".base_pose", 4, "[x, y, z, yaw]");
                            placement.basePose = BasePose{v[0], v[1], v[2], v[3]};
                        }
                        if (r["hand_yaw"].IsDefined())
                            placement.handYaw = readFinite(r["hand_yaw"], rp + ".hand_yaw");
                        if (r["start"].IsDefined())
                            placement.start = readArmValues(r["start"], rp + ".start");
                        scene.robots[name] = placement;
                    }
                }
                if (block["base_pose"].IsDefined())
                {
                    const std::vector<double> v =
                        readFiniteNumbers(block["base_pose"], path + ".base_pose", 4, "[x, y, z, yaw]");
                    scene.basePose = BasePose{v[0], v[1], v[2], v[3]};
                }
                if (block["hand_yaw"].IsDefined())
                    scene.handYaw = readFinite(block["hand_yaw"], path + ".hand_yaw");
                if (block["target"].IsDefined())
                {
                    const std::string target = readString(block["target"], path + ".target");
                    if (scene.findObject(target) == nullptr)
                        fail(path + ".target", "unknown object id '", target, "' (known: ", knownIds(scene.objects),
                             ")");
                    scene.target = target;
                }
                if (block["start"].IsDefined())
                    scene.start = readArmValues(block["start"], path + ".start");
                if (block["conveyor"].IsDefined())
                    scene.conveyor = readConveyor(block["conveyor"], path + ".conveyor", scene);
            }

            /// `conveyor: {belt: ID, direction: [dx, dy, dz], entry: [x, y, z]}`: every key required.
            ConveyorSpec readConveyor(const YAML::Node &node, const std::string &path, const Scene &scene) const
            {
                requireMap(node, path);
                checkKeys(node, path, {"belt", "direction", "entry"});
                for (const char *key : {"belt", "direction", "entry"})
                    if (!node[key].IsDefined())
                        fail(path, "missing ", key, " (conveyor: {belt: ID, direction: [dx, dy, dz], entry: [x, y, z]})");
                ConveyorSpec c;
                c.belt = readString(node["belt"], path + ".belt");
                if (scene.findObject(c.belt) == nullptr)
                    fail(path + ".belt", "unknown object id '", c.belt, "' (known: ", knownIds(scene.objects), ")");
                const std::vector<double> d = readFiniteNumbers(node["direction"], path + ".direction", 3, "[dx, dy, dz]");
                c.direction = Eigen::Vector3d(d[0], d[1], d[2]);
                const double n = c.direction.norm();
                if (!(n > 1e-9))
                    fail(path + ".direction", "must not be zero");
                c.direction /= n;
                const std::vector<double> e = readFiniteNumbers(node["entry"], path + ".entry", 3, "[x, y, z] (m)");
                c.entry = Eigen::Vector3d(e[0], e[1], e[2]);
                return c;
            }

            std::string source_;
            std::string baseDir_;  ///< directory relative mesh_file paths start from (empty: the working directory)
        };
    }  // namespace

    Eigen::Isometry3d BasePose::toIsometry() const
    {
        Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
        X_WB.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        X_WB.translation() = Eigen::Vector3d(x, y, z);
        return X_WB;
    }

    const SceneObject *Scene::findObject(const std::string &id) const
    {
        for (const auto &o : objects)
            if (o.id == id)
                return &o;
        return nullptr;
    }

    const SceneObject &Scene::object(const std::string &id) const
    {
        const SceneObject *o = findObject(id);
        if (o == nullptr)
            throwError("scene ", source, ": unknown object id '", id, "' (known: ", knownIds(objects), ")");
        return *o;
    }

    Scene parseScene(const std::string &yamlText, const std::string &sourceName)
    {
        YAML::Node root;
        try
        {
            root = YAML::Load(yamlText);
        }
        catch (const YAML::ParserException &e)
        {
            throwError(sourceName, ": YAML parse error at line ", e.mark.line + 1, ", column ", e.mark.column + 1,
                       ": ", e.msg);
        }
        try
        {
            return SceneReader(sourceName, std::filesystem::path(sourceName).parent_path().string()).read(root);
        }
        catch (const YAML::Exception &e)  // not expected: the reader checks node types before use
        {
            throwError(sourceName, ": YAML error: ", e.what());
        }
    }

    Scene loadScene(const std::string &path)
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throwError(path, ": cannot read scene file: is a directory");
        std::ifstream file(path, std::ios::binary);
        if (!file)
            throwError(path, ": cannot open scene file: ", std::strerror(errno));
        std::ostringstream text;
        text << file.rdbuf();
        if (file.bad())
            throwError(path, ": cannot read scene file");
        return parseScene(text.str(), path);
    }

    void validateTargetVelocity(const Eigen::Vector3d &v, const std::string &context)
    {
        if (!v.allFinite())
            throwError(context, ": target velocity must be finite, got [", v.x(), ", ", v.y(), ", ", v.z(), "]");
        if (v.norm() > kMaxTargetSpeed)
            throwError(context, ": target speed ", v.norm(), " m/s exceeds the maximum ", kMaxTargetSpeed, " m/s");
    }
}  // namespace ompl_grasp
