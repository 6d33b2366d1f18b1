// Shape example: grasp a capsule (scenes/shape_capsule.yaml) with BiGraspRRT and the LP scorer (the LP2 margin
// d* of frictional form closure), requiring at least 4 contacts.
// Usage: example_shape_capsule [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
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
        cfg.scene = root + "/scenes/shape_capsule.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        auto planner = std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation());
        planner->setScorer("lp");
        planner->setMinContacts(4);
        ss.setPlanner(planner);
        const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        if (!solved || !grasp.valid || grasp.contacts.size() < 4)
        {
            std::cerr << "capsule: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // Capsule rules: side grasps on the cylindrical part and grasps onto the hemispherical ends.
        std::cout << "capsule: grasp with " << grasp.contacts.size() << " contacts, LP score " << grasp.quality
                  << ", form-closure margin " << grasp.formClosureMargin << ", internal-force margin "
                  << grasp.internalForceMargin << "\n";
        return grasp.forceClosure ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
