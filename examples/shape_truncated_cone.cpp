// Shape example: grasp a truncated_cone (scenes/shape_truncated_cone.yaml) with BiGraspRRT and print the grasp it ends in.
// Usage: example_shape_truncated_cone [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <iostream>
#include <memory>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

int main(int argc, char **argv)
{
    const std::string root = argc > 1 ? argv[1] : OMPL_GRASP_DATA_DIR;
    ompl::RNG::setSeed(1);  // before anything random is created: same seed, same grasp
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try
    {
        ompl_grasp::GraspProblem::Config cfg;
        cfg.robot = root + "/robots/wam7_bh280.urdf";
        cfg.scene = root + "/scenes/shape_truncated_cone.yaml";  // target, base pose and start come from the scene
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation()));
        const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        if (!solved || !grasp.valid)
        {
            std::cerr << "truncated_cone: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // A truncated_cone has no preferred axis: the approach rules take directions around it (Miller et al. 2003).
        std::cout << "truncated_cone: grasp with " << grasp.contacts.size() << " contacts, epsilon quality "
                  << grasp.quality << ", spread " << grasp.spread << " rad\n";
        for (const ompl_grasp::Contact &c : grasp.contacts)
            std::cout << "  contact at " << c.position.transpose() << " (m), inward normal " << c.normal.transpose()
                      << "\n";
        std::cout << "path: " << ss.getSolutionPath().getStateCount() << " states, planned in "
                  << ss.getLastPlanComputationTime() << " s\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
