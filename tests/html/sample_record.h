/* A synthetic PlanRecord for the HTML report tests (no planning: table, can, a small moving "robot"). */
#ifndef OMPL_GRASP_TESTS_HTML_SAMPLE_RECORD_H
#define OMPL_GRASP_TESTS_HTML_SAMPLE_RECORD_H

#include <cmath>
#include <memory>
#include <string>

#include "../../examples/tools/PlanRecord.h"

namespace ompl_grasp_test
{
    inline ompl_grasp::ShapeSpec shape(ompl_grasp::ShapeType type, std::vector<double> dimensions)
    {
        ompl_grasp::ShapeSpec s;
        s.type = type;
        s.dimensions = std::move(dimensions);
        return s;
    }

    inline Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0, double pitch = 0.0)
    {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation() = Eigen::Vector3d(x, y, z);
        X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
                         .toRotationMatrix();
        return X;
    }

    /** A record with: a table (box) and a target can (cylinder) plus a "shelf" object holding the other five
        primitive types; a 7-primitive robot (cylinder base, two capsule links, box palm, three capsule
        fingers) swinging towards the can over \a samples samples spaced \a dt apart; three contacts on the
        can; \a treeCount grasp-frame tree points on a spiral; fixed timing numbers (see the tests). With
        \a extraLinks > 0, that many more small box primitives ride along on the palm (for size tests). */
    inline ompl_grasp::tools::PlanRecord sampleRecord(std::size_t samples = 50, double dt = 0.02,
                                                      std::size_t treeCount = 300, std::size_t extraLinks = 0)
    {
        using namespace ompl_grasp;
        tools::PlanRecord r;
        r.robot = "robots/wam7_bh280.urdf";
        r.scene = "scenes/synthetic.yaml";
        r.target = "Can1";
        r.planner = "BiGraspRRT";
        r.seed = 42;
        r.timeLimit = 10.0;
        r.params = {{"range", "0.5"}, {"grasp_probability", "0.1"}};
        r.success = true;
        r.planTime = 1.25;
        r.timeRrt = 0.5;
        r.timeApproach = 0.25;
        r.timeScoring = 0.125;
        r.timeIk = 0.0625;  // other: 0.3125
        r.graspAttempts = 17;
        r.pathLength = 2.345;
        r.executionLowerBound = 0.5123;
        r.armMotionDuration = 0.6789;

        // scene: table, can, shelf of other primitives
        SceneObject table{"table", {{shape(ShapeType::Box, {1.0, 0.8, 0.05}), pose(0.7, 0.0, 0.375)}}, {}, {}};
        SceneObject can{"Can1", {{shape(ShapeType::Cylinder, {0.12, 0.033}), pose(0.6, 0.1, 0.46)}}, {}, {}};
        SceneObject shelf{"shelf",
                          {{shape(ShapeType::Sphere, {0.04}), pose(0.9, -0.25, 0.44)},
                           {shape(ShapeType::Cone, {0.1, 0.04}), pose(0.9, -0.1, 0.45)},
                           {shape(ShapeType::Ellipsoid, {0.05, 0.03, 0.02}), pose(0.9, 0.05, 0.42, 0.5)},
                           {shape(ShapeType::Capsule, {0.08, 0.02}), pose(0.9, 0.2, 0.44, 0.0, 1.2)},
                           {shape(ShapeType::TruncatedCone, {0.08, 0.04, 0.02}), pose(0.75, -0.3, 0.44)}},
                          {},
                          {}};
        // a mesh obstacle (a tetrahedron) and a floor plane
        SceneObject bracket{"bracket", {}, {}, {}};
        auto tetra = std::make_shared<TriangleMesh>();
        tetra->vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
        tetra->triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
        bracket.meshes.push_back({tetra, pose(0.4, -0.3, 0.4), "", Eigen::Vector3d::Ones()});
        SceneObject floor{"floor", {}, {}, {}};
        floor.planes.push_back(ScenePlane{});
        r.objects = {table, can, shelf, bracket, floor};

        // robot: a planar two-link arm on a pedestal at the origin reaching from above towards the can
        r.trajectory.dt = dt;
        r.links = {{"base", shape(ShapeType::Cylinder, {0.3, 0.08}), {}},
                   {"upper_arm", shape(ShapeType::Capsule, {0.35, 0.045}), {}},
                   {"forearm", shape(ShapeType::Capsule, {0.27, 0.04}), {}},
                   {"bh_palm", shape(ShapeType::Box, {0.08, 0.08, 0.04}), {}},
                   {"bh_finger_1", shape(ShapeType::Capsule, {0.06, 0.01}), {}},
                   {"bh_finger_2", shape(ShapeType::Capsule, {0.06, 0.01}), {}},
                   {"bh_finger_3", shape(ShapeType::Capsule, {0.06, 0.01}), {}}};
        for (std::size_t e = 0; e < extraLinks; ++e)
            r.links.push_back({"bh_extra_" + std::to_string(e), shape(ShapeType::Box, {0.01, 0.01, 0.01}), {}});
        const double yawGoal = std::atan2(0.1, 0.6);
        for (std::size_t k = 0; k < samples; ++k)
        {
            TrajectoryPoint point;
            point.t = static_cast<double>(k) * dt;
            r.trajectory.points.push_back(point);
            const double s = samples > 1 ? static_cast<double>(k) / static_cast<double>(samples - 1) : 1.0;
            const double yaw = -1.2 + (yawGoal + 1.2) * s;
            const double shoulder = 0.1 + 0.35 * s;  // from the vertical; ends with the fingers at the can
            const double elbow = 0.3 + 1.415 * s;
            const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0.0);
            const Eigen::Vector3d shoulderPos(0.0, 0.0, 0.3);
            const double l1 = 0.45, l2 = 0.37;
            const Eigen::Vector3d a1 = std::sin(shoulder) * dir + std::cos(shoulder) * Eigen::Vector3d::UnitZ();
            const Eigen::Vector3d elbowPos = shoulderPos + l1 * a1;
            const Eigen::Vector3d a2 =
                std::sin(shoulder + elbow) * dir + std::cos(shoulder + elbow) * Eigen::Vector3d::UnitZ();
            const Eigen::Vector3d wristPos = elbowPos + l2 * a2;
            auto along = [](const Eigen::Vector3d &from, const Eigen::Vector3d &axis, double offset) {
                Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
                X.translation() = from + offset * axis;
                return X;
            };
            r.links[0].X_WS.push_back(pose(0.0, 0.0, 0.15, yaw));
            r.links[1].X_WS.push_back(along(shoulderPos, a1, l1 / 2));
            r.links[2].X_WS.push_back(along(elbowPos, a2, l2 / 2));
            const Eigen::Isometry3d palm = along(wristPos, a2, 0.02);
            r.links[3].X_WS.push_back(palm);
            for (int f = 0; f < 3; ++f)
            {
                const double angle = 2.0 * M_PI * f / 3.0;
                Eigen::Isometry3d X = palm;
                X.translate(Eigen::Vector3d(0.03 * std::cos(angle), 0.03 * std::sin(angle), 0.06));
                r.links[4 + f].X_WS.push_back(X);
            }
            for (std::size_t e = 0; e < extraLinks; ++e)
            {
                Eigen::Isometry3d X = palm;
                X.translate(Eigen::Vector3d(0.0, 0.0, 0.01 * static_cast<double>(e)));
                r.links[7 + e].X_WS.push_back(X);
            }
        }
        const double duration = samples > 0 ? static_cast<double>(samples - 1) * dt : 0.0;
        r.trajectory.duration = duration;
        r.executionDuration = duration;
        r.trajectory.phases = {{"approach", 0.0, 0.6 * duration, true, 0.5},
                               {"close", 0.6 * duration, 0.8 * duration, false, 0.0},
                               {"lift", 0.8 * duration, duration, true, 0.0}};

        // grasp: three contacts around the can's side at its mid height, normals into the can
        r.grasp.valid = true;
        r.grasp.quality = 0.1234;
        r.grasp.scorer = "epsilon";
        r.grasp.forceClosure = true;
        r.grasp.X_WG = pose(0.6, 0.1, 0.56, 0.0, M_PI);
        for (int c = 0; c < 3; ++c)
        {
            const double angle = 2.0 * M_PI * c / 3.0 + 0.3;
            Contact contact;
            const Eigen::Vector3d radial(std::cos(angle), std::sin(angle), 0.0);
            contact.position = Eigen::Vector3d(0.6, 0.1, 0.46) + 0.033 * radial;
            contact.normal = -radial;
            contact.link = 4 + c;
            r.grasp.contacts.push_back(contact);
        }

        // tree: grasp-frame positions on a spiral above the table
        for (std::size_t k = 0; k < treeCount; ++k)
        {
            const double u = static_cast<double>(k) / 20.0;
            r.treePoints.emplace_back(0.35 + 0.02 * u * std::cos(u), 0.02 * u * std::sin(u),
                                      0.9 - 0.02 * static_cast<double>(k % 20));
        }
        return r;
    }
    /** Two grasps of the sample can for a failed record: the record's last-sample poses of its palm and fingers
        (links 3..6) moved 5 cm to either side. */
    inline std::vector<ompl_grasp::tools::FoundGrasp> sampleFoundGrasps(const ompl_grasp::tools::PlanRecord &record)
    {
        std::vector<ompl_grasp::tools::FoundGrasp> out;
        for (double dy : {-0.05, 0.05})
        {
            ompl_grasp::tools::FoundGrasp f;
            f.X_WG = pose(0.85, dy, 0.8);
            f.quality = 0.05 + dy;
            for (std::size_t i = 3; i < 7 && i < record.links.size(); ++i)
            {
                Eigen::Isometry3d X = record.links[i].X_WS.empty() ? Eigen::Isometry3d::Identity() : record.links[i].X_WS.back();
                X.translation().y() += dy;
                f.hand.emplace_back(i, X);
            }
            out.push_back(f);
        }
        return out;
    }
}  // namespace ompl_grasp_test

#endif
