// Shape example: grasp a box (scenes/shape_box.yaml) with BiGraspRRT, scoring grasps with Harada's friction
// ellipsoid approximation; the planner parameter is set by string, as Benchmark and config files do.
// Usage: example_shape_box [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <iostream>
#include <memory>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

int main(int argc, char **argv)
{
    const std::string root = argc > 1 ? argv[1] : OMPL_GRASP_DATA_DIR;
    ompl::RNG::setSeed(1);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        ompl_grasp::GraspProblem::Config cfg;
        cfg.robot = root + "/robots/wam7_bh280.urdf";
        cfg.scene = root + "/scenes/shape_box.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        auto planner = std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation());
        if (!planner->params().setParam("scorer", "harada"))  // "epsilon" | "lp" | "harada"
            return 2;
        ss.setPlanner(planner);
        const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        if (!solved || !grasp.valid)
        {
            std::cerr << "box: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // Box rules approach a face centre, the fingers closing across the face's shorter side (Miller et al. 2003).
        std::cout << "box: grasp with " << grasp.contacts.size() << " contacts, harada score " << grasp.quality
                  << ", grasp frame at " << grasp.X_WG.translation().transpose() << " (m, world)\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
