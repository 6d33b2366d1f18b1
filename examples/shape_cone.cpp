// Shape example: grasp a cone (scenes/shape_cone.yaml) with BiGraspRRT, then time-parameterise the execution:
// the path to the pre-grasp and the straight approach at the URDF velocity limits, then the hand closing.
// Usage: example_shape_cone [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include <vector>

#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample cone{"cone", "shape_cone.yaml"};
    cone.report = [](GraspProblem &problem, const GraspResult &grasp, int) {
        // The executable path ends pre-grasp -> grasp (straight stand-off approach, verified by the goal); it is
        // timed as planned here (ompl_grasp_plan shortcuts it first, which usually saves seconds).
        const ompl::geometric::PathGeometric path = problem.executionPath();
        std::vector<ArmVector> approach;
        for (std::size_t i = 0; i < path.getStateCount(); ++i)
            approach.push_back(ArmStateSpace::toArm(path.getState(i)));
        TrajectoryLimits limits;
        limits.maxVelocity = problem.robotModel()->armVelocity();  // rad/s
        const Trajectory t = graspAndLift(approach, grasp.preshape, grasp.handJoints, {approach.back()}, limits);
        std::cout << "cone: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  execution " << t.duration << " s: arm " << t.armMotionDuration
                  << " s (velocity-limited lower bound " << t.lowerBound << " s), then the hand closes\n";
        return grasp.forceClosure && t.armMotionDuration >= t.lowerBound;
    };
    return examples::runShapeExample(argc, argv, cone);
}
