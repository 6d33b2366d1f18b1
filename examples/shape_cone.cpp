// Shape example: grasp a cone (scenes/shape_cone.yaml) with BiGraspRRT, then time-parameterise the execution:
// the path to the pre-grasp and the straight approach at the URDF velocity limits, then the hand closing.
// Usage: example_shape_cone [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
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
        cfg.scene = root + "/scenes/shape_cone.yaml";
        ompl_grasp::GraspProblem problem(cfg);

        auto &ss = problem.simpleSetup();
        ss.setPlanner(std::make_shared<ompl_grasp::BiGraspRRT>(problem.spaceInformation()));
        const bool solved = ss.solve(5.0) && ss.haveExactSolutionPath();
        const ompl_grasp::GraspResult grasp = problem.graspResult();
        if (!solved || !grasp.valid)
        {
            std::cerr << "cone: no grasp found: " << grasp.reason << "\n";
            return 1;
        }
        // The executable path ends pre-grasp -> grasp (straight stand-off approach, verified by the goal); it is
        // timed as planned here (ompl_grasp_plan shortcuts it first, which usually saves seconds).
        const ompl::geometric::PathGeometric path = problem.executionPath();
        std::vector<ompl_grasp::ArmVector> approach;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            approach.push_back(ompl_grasp::ArmStateSpace::toArm(path.getState(i)));
        ompl_grasp::TrajectoryLimits limits;
        limits.maxVelocity = problem.robotModel()->armVelocity();
        const ompl_grasp::Trajectory t =
            ompl_grasp::graspAndLift(approach, grasp.preshape, grasp.handJoints, {approach.back()}, limits);
        std::cout << "cone: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  execution " << t.duration << " s: arm " << t.armMotionDuration
                  << " s (velocity-limited lower bound " << t.lowerBound << " s), then the hand closes\n";
        return grasp.forceClosure && t.armMotionDuration >= t.lowerBound ? 0 : 1;
    }
    catch (const ompl_grasp::Error &e)
    {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
}
