// Shape example: grasp convex polyhedra given by their vertices (scene type convex_polyhedron) with BiGraspRRT:
// a hexagonal prism, a wedge, a pyramid frustum and a random convex hull (scenes/shape_<name>.yaml, written by
// scripts/make_polyhedron_scenes.py). The polyhedron rules approach the faces along their normals, or close across
// two opposite faces; the hand closes on the exact hull.
// Usage: example_shape_convex_polyhedron [SOURCE_DIR [NAME]]   NAME: hex_prism (default), wedge, pyramid_frustum,
//        random_hull   (exit 0: grasp found, 1: none, 2: bad input)
#include "shape_example.h"

using namespace ompl_grasp;

int main(int argc, char **argv)
{
    const std::string name = argc > 2 ? argv[2] : "hex_prism";
    examples::ShapeExample polyhedron{name, "shape_" + name + ".yaml"};
    polyhedron.report = [name](GraspProblem &, const GraspResult &grasp, int) {
        std::cout << name << ": grasp with " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << ", grasp frame at " << grasp.X_WG.translation().transpose() << " (m, world)\n";
        return grasp.forceClosure;
    };
    return examples::runShapeExample(argc, argv, polyhedron);
}
