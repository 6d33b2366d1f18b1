// Shape example: grasp a box (scenes/shape_box.yaml) with BiGraspRRT, scoring grasps with Harada's friction
// ellipsoid approximation; the planner parameter is set by string, as Benchmark and config files do.
// Box rules approach a face centre, the fingers closing across the face's shorter side (Miller et al. 2003).
// Usage: example_shape_box [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample box{"box", "shape_box.yaml"};
    box.planner = [](const ompl::base::SpaceInformationPtr &si) {
        auto planner = std::make_shared<BiGraspRRT>(si);
        if (!planner->params().setParam("scorer", "harada"))  // "epsilon" | "lp" | "harada"
            throwError("scorer: harada refused");
        return planner;
    };
    box.report = [](GraspProblem &, const GraspResult &grasp, int) {
        std::cout << "box: grasp with " << grasp.contacts.size() << " contacts, harada score " << grasp.quality
                  << ", grasp frame at " << grasp.X_WG.translation().transpose() << " (m, world)\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, box);
}
