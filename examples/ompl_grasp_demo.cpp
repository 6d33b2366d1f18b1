// ompl_grasp_demo: load the robot and a scene, print a summary and check a few states.
// (The planning demo replaces this once the planners land; see README.)
#include <chrono>
#include <cstring>
#include <iostream>

#include <ompl/base/SpaceInformation.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    std::string robot = "robots/wam7_bh280.urdf", scenePath = "scenes/motion_bench_maker/table.yaml";
    for (int i = 1; i + 1 < argc; i += 2)
    {
        if (!std::strcmp(argv[i], "--robot"))
            robot = argv[i + 1];
        else if (!std::strcmp(argv[i], "--scene"))
            scenePath = argv[i + 1];
        else
        {
            std::cerr << "usage: ompl_grasp_demo [--robot URDF] [--scene YAML]\n";
            return 2;
        }
    }
    try
    {
        const Scene scene = loadScene(scenePath);
        RobotModelOptions opt;
        if (scene.basePose)
            opt.X_WB = scene.basePose->toIsometry();
        if (scene.handYaw)
            opt.handYaw = *scene.handYaw;
        auto model = RobotModel::fromUrdfFile(robot, opt);
        std::cout << model->summary();
        std::cout << "scene " << scenePath << ": " << scene.objects.size() << " objects";
        if (scene.target)
            std::cout << ", target '" << *scene.target << "'";
        std::cout << "\n";
        const auto t0 = std::chrono::steady_clock::now();
        auto collision = std::make_shared<CollisionScene>(model, scene.objects);
        const auto t1 = std::chrono::steady_clock::now();
        std::cout << "collision scene: " << collision->robotGeometries().size() << " robot primitives, "
                  << collision->objectGeometries().size() << " object primitives, " << collision->selfPairs().size()
                  << " of " << collision->candidateSelfPairs() << " self-collision pairs kept (built in "
                  << std::chrono::duration<double, std::milli>(t1 - t0).count() << " ms)\n";
        auto space = std::make_shared<ArmStateSpace>(model);
        auto si = std::make_shared<ompl::base::SpaceInformation>(space);
        auto checker = std::make_shared<ArmValidityChecker>(si, collision);
        if (scene.start)
        {
            ArmVector q;
            for (int i = 0; i < kArmDof; ++i)
                q[i] = (*scene.start)[i];
            CollisionReport report;
            const bool ok = checker->isValid(q, &report);
            std::cout << "start state: " << (ok ? "valid" : "INVALID (" + report.describe(*collision) + ")") << "\n";
        }
        ompl::RNG rng(1);
        const int n = 100000;
        int valid = 0;
        ArmVector q;
        const auto t2 = std::chrono::steady_clock::now();
        for (int k = 0; k < n; ++k)
        {
            for (int i = 0; i < kArmDof; ++i)
                q[i] = rng.uniformReal(model->armLower()[i], model->armUpper()[i]);
            valid += checker->isValid(q);
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count();
        std::cout << "random states: " << valid << " of " << n << " valid; " << static_cast<int>(n / s)
                  << " checks/s on one core\n";
        if (scene.target)
        {
            const SceneObject &target = scene.object(*scene.target);
            RobotData data(*model);
            IkRequest req;
            req.X_WF.translation() = target.primitives[0].X_WS.translation();
            const Eigen::Vector3d z = (req.X_WF.translation() - model->basePose().translation()).normalized();
            const Eigen::Vector3d zh = Eigen::Vector3d(z.x(), z.y(), 0).normalized();
            req.X_WF.linear().col(2) = zh;
            req.X_WF.linear().col(1) = Eigen::Vector3d::UnitZ();
            req.X_WF.linear().col(0) = Eigen::Vector3d::UnitZ().cross(zh);
            IkResult res;
            const bool ok = solveIk(*model, data, req, rng, res);
            std::cout << "IK to a side grasp of '" << target.id << "': " << (ok ? "reached" : "not reached")
                      << " (error " << res.positionError * 1000 << " mm, " << res.orientationError << " rad, "
                      << res.iterations << " iterations)\n";
        }
        return 0;
    }
    catch (const Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
