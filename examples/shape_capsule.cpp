// Shape example: grasp a capsule (scenes/shape_capsule.yaml) with BiGraspRRT and the LP scorer (the LP2 margin
// d* of frictional form closure), requiring at least 4 contacts.
// Capsule rules: side grasps on the cylindrical part and grasps onto the hemispherical ends.
// Usage: example_shape_capsule [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    examples::ShapeExample capsule{"capsule", "shape_capsule.yaml"};
    capsule.planner = [](const ompl::base::SpaceInformationPtr &si) {
        auto planner = std::make_shared<BiGraspRRT>(si);
        planner->setScorer("lp");
        planner->setMinContacts(4);
        return planner;
    };
    capsule.report = [](GraspProblem &, const GraspResult &grasp, int) {
        std::cout << "capsule: grasp with " << grasp.contacts.size() << " contacts, LP score " << grasp.quality
                  << ", form-closure margin " << grasp.formClosureMargin << ", internal-force margin "
                  << grasp.internalForceMargin << "\n";
        return grasp.forceClosure && grasp.contacts.size() >= 4;
    };
    return examples::runShapeExample(argc, argv, capsule);
}
