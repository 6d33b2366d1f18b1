/* ompl_grasp: a Scene written back as MoveIt PlanningScene YAML with the ompl_grasp block (sceneToYaml); the
   reader is Scene.cpp. */
#include "ompl_grasp/validity/Scene.h"

#include <array>
#include <charconv>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ompl_grasp/Error.h"
#include "SceneInternal.h"

namespace ompl_grasp
{
    namespace
    {
        using scene_detail::kWorldFrame;

        /// Shortest decimal text that reads back as the same double.
        std::string formatNumber(double value)
        {
            char buffer[64];
            const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
            return std::string(buffer, result.ptr);
        }

        template <typename Container>
        void emitNumbers(YAML::Emitter &out, const Container &values)
        {
            out << YAML::Flow << YAML::BeginSeq;
            for (double v : values)
                out << formatNumber(v);
            out << YAML::EndSeq;
        }

        void emitPose(YAML::Emitter &out, const Eigen::Isometry3d &X)
        {
            const Eigen::Vector3d t = X.translation();
            Eigen::Quaterniond q(X.rotation());
            q.normalize();
            if (q.w() < 0.0)
                q.coeffs() = -q.coeffs();
            out << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
            emitNumbers(out, std::array<double, 3>{t.x(), t.y(), t.z()});
            out << YAML::Key << "orientation" << YAML::Value;
            emitNumbers(out, std::array<double, 4>{q.x(), q.y(), q.z(), q.w()});
            out << YAML::EndMap;
        }
    }  // namespace

    std::string sceneToYaml(const Scene &scene)
    {
        YAML::Emitter out;
        out << YAML::BeginMap;
        out << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
        out << YAML::Key << "collision_objects" << YAML::Value << YAML::BeginSeq;
        for (const auto &object : scene.objects)
        {
            out << YAML::BeginMap;
            out << YAML::Key << "header" << YAML::Value << YAML::BeginMap << YAML::Key << "frame_id" << YAML::Value
                << kWorldFrame << YAML::EndMap;
            out << YAML::Key << "id" << YAML::Value << object.id;
            out << YAML::Key << "primitives" << YAML::Value << YAML::BeginSeq;
            for (const auto &p : object.primitives)
            {
                out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << shapeTypeName(p.shape.type);
                if (p.shape.type == ShapeType::ConvexPolyhedron)
                {
                    out << YAML::Key << "vertices" << YAML::Value << YAML::BeginSeq;
                    for (const Eigen::Vector3d &v : p.shape.vertices)
                        emitNumbers(out, std::vector<double>{v.x(), v.y(), v.z()});
                    out << YAML::EndSeq;
                }
                else
                {
                    out << YAML::Key << "dimensions" << YAML::Value;
                    emitNumbers(out, p.shape.dimensions);
                }
                out << YAML::EndMap;
            }
            out << YAML::EndSeq;
            out << YAML::Key << "primitive_poses" << YAML::Value << YAML::BeginSeq;
            for (const auto &p : object.primitives)
                emitPose(out, p.X_WS);
            out << YAML::EndSeq;
            if (!object.meshes.empty())
            {
                out << YAML::Key << "meshes" << YAML::Value << YAML::BeginSeq;
                for (const auto &m : object.meshes)
                {
                    out << YAML::BeginMap << YAML::Key << "vertices" << YAML::Value << YAML::BeginSeq;
                    for (const Eigen::Vector3d &v : m.mesh->vertices)
                    {
                        out << YAML::Flow << YAML::BeginMap;
                        out << YAML::Key << "x" << YAML::Value << formatNumber(v.x());
                        out << YAML::Key << "y" << YAML::Value << formatNumber(v.y());
                        out << YAML::Key << "z" << YAML::Value << formatNumber(v.z());
                        out << YAML::EndMap;
                    }
                    out << YAML::EndSeq << YAML::Key << "triangles" << YAML::Value << YAML::BeginSeq;
                    for (const Eigen::Vector3i &t : m.mesh->triangles)
                    {
                        out << YAML::Flow << YAML::BeginMap << YAML::Key << "vertex_indices" << YAML::Value;
                        out << YAML::Flow << YAML::BeginSeq << t[0] << t[1] << t[2] << YAML::EndSeq << YAML::EndMap;
                    }
                    out << YAML::EndSeq << YAML::EndMap;
                }
                out << YAML::EndSeq;
                out << YAML::Key << "mesh_poses" << YAML::Value << YAML::BeginSeq;
                for (const auto &m : object.meshes)
                    emitPose(out, m.X_WM);
                out << YAML::EndSeq;
            }
            if (!object.planes.empty())
            {
                out << YAML::Key << "planes" << YAML::Value << YAML::BeginSeq;
                for (const auto &p : object.planes)
                {
                    out << YAML::BeginMap << YAML::Key << "coef" << YAML::Value;
                    emitNumbers(out, std::array<double, 4>{p.coef[0], p.coef[1], p.coef[2], p.coef[3]});
                    out << YAML::EndMap;
                }
                out << YAML::EndSeq;
                out << YAML::Key << "plane_poses" << YAML::Value << YAML::BeginSeq;
                for (const auto &p : object.planes)
                    emitPose(out, p.X_WP);
                out << YAML::EndSeq;
            }
            out << YAML::EndMap;
        }
        out << YAML::EndSeq << YAML::EndMap;

        if (scene.basePose || scene.handYaw || scene.target || scene.start || !scene.robots.empty() ||
            scene.targetVelocity || scene.conveyor)
        {
            out << YAML::Key << "ompl_grasp" << YAML::Value << YAML::BeginMap;
            if (scene.basePose)
            {
                const BasePose &b = *scene.basePose;
                out << YAML::Key << "base_pose" << YAML::Value;
                emitNumbers(out, std::array<double, 4>{b.x, b.y, b.z, b.yaw});
            }
            if (scene.handYaw)
                out << YAML::Key << "hand_yaw" << YAML::Value << formatNumber(*scene.handYaw);
            if (scene.target)
                out << YAML::Key << "target" << YAML::Value << *scene.target;
            if (scene.start)
            {
                out << YAML::Key << "start" << YAML::Value;
                emitNumbers(out, *scene.start);
            }
            if (!scene.robots.empty())
            {
                out << YAML::Key << "robots" << YAML::Value << YAML::BeginMap;
                for (const auto &kv : scene.robots)
                {
                    out << YAML::Key << kv.first << YAML::Value << YAML::BeginMap;
                    if (kv.second.basePose)
                    {
                        const BasePose &b = *kv.second.basePose;
                        out << YAML::Key << "base_pose" << YAML::Value;
                        emitNumbers(out, std::array<double, 4>{b.x, b.y, b.z, b.yaw});
                    }
                    if (kv.second.handYaw)
                        out << YAML::Key << "hand_yaw" << YAML::Value << formatNumber(*kv.second.handYaw);
                    if (kv.second.start)
                    {
                        out << YAML::Key << "start" << YAML::Value;
                        emitNumbers(out, *kv.second.start);
                    }
                    out << YAML::EndMap;
                }
                out << YAML::EndMap;
            }
            if (scene.targetVelocity)
            {
                const Eigen::Vector3d &v = *scene.targetVelocity;
                out << YAML::Key << "target_motion" << YAML::Value << YAML::BeginMap << YAML::Key << "linear_velocity"
                    << YAML::Value;
                emitNumbers(out, std::array<double, 3>{v.x(), v.y(), v.z()});
                out << YAML::EndMap;
            }
            if (scene.conveyor)
            {
                const ConveyorSpec &c = *scene.conveyor;
                out << YAML::Key << "conveyor" << YAML::Value << YAML::BeginMap << YAML::Key << "belt" << YAML::Value
                    << c.belt << YAML::Key << "direction" << YAML::Value;
                emitNumbers(out, std::array<double, 3>{c.direction.x(), c.direction.y(), c.direction.z()});
                out << YAML::Key << "entry" << YAML::Value;
                emitNumbers(out, std::array<double, 3>{c.entry.x(), c.entry.y(), c.entry.z()});
                out << YAML::EndMap;
            }
            out << YAML::EndMap;
        }
        out << YAML::EndMap;
        if (!out.good())
            throwError("sceneToYaml: YAML emitter error: ", out.GetLastError());
        return std::string(out.c_str()) + "\n";
    }
}  // namespace ompl_grasp
