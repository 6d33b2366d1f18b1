// Shape example: grasp an ellipsoid (scenes/shape_ellipsoid.yaml) with GraspRRT (Vahrenkamp et al. 2010: one
// tree, approach trajectories toward the object surface) and print the seed's time breakdown.
// Usage: example_shape_ellipsoid [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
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
        cfg.scene = root + "/scenes/shape_ellipsoid.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        auto planner = std::make_shared<ompl_grasp::GraspRRT>(problem.spaceInformation());
        planner->setGraspProbability(0.2);  // approach attempts per iteration (default 0.1)
        ss.setPlanner(planner);
        const bool solved = ss.solve(10.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        if (!solved || !grasp.valid)
        {
            std::cerr << "ellipsoid: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // RRT build-up, approach movements and grasp scoring, as Vahrenkamp et al. profile them
        const ompl_grasp::GraspPlannerTiming t = planner->timing();
        std::cout << "ellipsoid: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  planned in " << t.total << " s: RRT " << t.rrt << " s, approach " << t.approach
                  << " s, scoring " << t.scoring << " s (" << t.graspAttempts << " grasps scored)\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
