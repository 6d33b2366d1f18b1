// Shape example: grasp an ellipsoid (scenes/shape_ellipsoid.yaml) with GraspRRT (Vahrenkamp et al. 2010: one
// tree, approach trajectories toward the object surface) and print the seed's time breakdown.
// Usage: example_shape_ellipsoid [SOURCE_DIR]   (exit 0: grasp found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    std::shared_ptr<GraspRRT> planner;
    examples::ShapeExample ellipsoid{"ellipsoid", "shape_ellipsoid.yaml"};
    ellipsoid.timeLimit = 10.0;
    ellipsoid.planner = [&planner](const ompl::base::SpaceInformationPtr &si) {
        planner = std::make_shared<GraspRRT>(si);
        planner->setGraspProbability(0.2);  // approach attempts per iteration (default 0.1)
        return planner;
    };
    ellipsoid.report = [&planner](GraspProblem &, const GraspResult &grasp, int) {
        // RRT build-up, approach movements and grasp scoring, as Vahrenkamp et al. profile them
        const GraspPlannerTiming t = planner->timing();
        std::cout << "ellipsoid: grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << "\n  planned in " << t.total << " s: RRT " << t.rrt << " s, approach " << t.approach
                  << " s, scoring " << t.scoring << " s (" << t.graspAttempts << " grasps scored)\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, ellipsoid);
}
