// Shape example: grasp a sphere (scenes/shape_sphere.yaml) with BiGraspRRT and print the grasp it ends in.
// A sphere has no preferred axis: the approach rules take directions around it (Miller et al. 2003).
// Usage: example_shape_sphere [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample sphere{"sphere", "shape_sphere.yaml"};  // BiGraspRRT (the default planner), 5 s
    sphere.report = [](GraspProblem &problem, const GraspResult &grasp, int) {
        std::cout << "sphere: grasp with " << grasp.contacts.size() << " contacts, epsilon quality "
                  << grasp.quality << ", spread " << grasp.spread << " rad\n";
        for (const Contact &c : grasp.contacts)  // world frame W
            std::cout << "  contact at " << c.position.transpose() << " (m), inward normal " << c.normal.transpose()
                      << "\n";
        const auto &ss = problem.simpleSetup();
        std::cout << "path: " << ss.getSolutionPath().getStateCount() << " states, planned in "
                  << ss.getLastPlanComputationTime() << " s\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, sphere);
}
