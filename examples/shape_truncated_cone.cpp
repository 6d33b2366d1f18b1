// Shape example: grasp a truncated cone (scenes/shape_truncated_cone.yaml) with BiGraspRRT, twice: GraspProblem
// clear() forgets the grasps and the solution, so the second query starts from scratch.
// Usage: example_shape_truncated_cone [SOURCE_DIR]   (exit 0: grasps found, 1: none, 2: bad input)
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
        cfg.scene = root + "/scenes/shape_truncated_cone.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation()));
        for (int query = 1; query <= 2; ++query)
        {
            const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
            const ompl_grasp::GraspResult grasp = problem.graspResult();
            if (!solved || !grasp.valid || !grasp.forceClosure)
            {
                std::cerr << "truncated cone: query " << query << ": no grasp found: " << grasp.reason << "\n";
                return 1;
            }
            // Frustum rules: side grasps against the slanted surface, and grasps onto either cap.
            std::cout << "truncated cone, query " << query << ": " << grasp.contacts.size() << " contacts, quality "
                      << grasp.quality << ", " << problem.goalRegion()->graspCount() << " grasp(s) stored, "
                      << ss.getLastPlanComputationTime() << " s\n";
            problem.clear();
        }
        return 0;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
