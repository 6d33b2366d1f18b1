// Shape example: grasp a truncated cone (scenes/shape_truncated_cone.yaml) with BiGraspRRT, twice: GraspProblem
// clear() forgets the grasps and the solution, so the second query starts from scratch.
// Frustum rules: side grasps against the slanted surface, and grasps onto either cap.
// Usage: example_shape_truncated_cone [SOURCE_DIR]   (exit 0: grasps found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample frustum{"truncated cone", "shape_truncated_cone.yaml"};
    frustum.queries = 2;  // runShapeExample calls problem.clear() before the second
    frustum.report = [](GraspProblem &problem, const GraspResult &grasp, int query) {
        std::cout << "truncated cone, query " << query << ": " << grasp.contacts.size() << " contacts, quality "
                  << grasp.quality << ", " << problem.goalRegion()->graspCount() << " grasp(s) stored, "
                  << problem.simpleSetup().getLastPlanComputationTime() << " s\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, frustum);
}
