// Mesh example: grasp a real object given as a triangle mesh (scenes/mesh_targets/mug.yaml, the mug of
// scenes/objects/mug.obj on the table) with BiGraspRRT. The goal region abstracts the mesh into primitives
// (goals/ObjectAbstraction.h) and samples the approach rules on them, while the hand closes on the mesh itself:
// the example prints the abstraction and checks that every contact lies on the mesh's surface.
// Usage: example_mesh_object [SOURCE_DIR] [SCENE_UNDER_scenes/]   (exit 0: grasp found, 1: none, 2: bad input)
#include <algorithm>
#include <limits>

#include "shape_example.h"

using namespace ompl_grasp;

namespace
{
    /** Distance (m) of p from the segment ab. */
    double segmentDistance(const Eigen::Vector3d &p, const Eigen::Vector3d &a, const Eigen::Vector3d &b)
    {
        const Eigen::Vector3d ab = b - a;
        const double t = std::clamp(ab.dot(p - a) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        return (p - (a + t * ab)).norm();
    }

    /** Distance (m) of the world point p from the triangles of the object's meshes (brute force: an example). */
    double distanceToMesh(const SceneObject &object, const Eigen::Vector3d &p)
    {
        double best = std::numeric_limits<double>::infinity();
        for (const SceneMesh &m : object.meshes)
            for (const Eigen::Vector3i &t : m.mesh->triangles)
            {
                const Eigen::Vector3d a = m.X_WM * m.mesh->vertices[t[0]], b = m.X_WM * m.mesh->vertices[t[1]],
                                      c = m.X_WM * m.mesh->vertices[t[2]];
                const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
                const Eigen::Vector3d q = p - n.dot(p - a) * n;  // projection onto the triangle's plane
                const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                                    (a - c).cross(q - c).dot(n) >= 0;
                best = std::min(best, inside ? std::abs(n.dot(p - a))
                                             : std::min({segmentDistance(p, a, b), segmentDistance(p, b, c),
                                                         segmentDistance(p, c, a)}));
            }
        return best;
    }
}  // namespace

int main(int argc, char **argv)
{
    examples::ShapeExample mesh{"mesh object", argc > 2 ? argv[2] : "mesh_targets/mug.yaml"};
    mesh.report = [](GraspProblem &problem, const GraspResult &grasp, int) {
        const GraspTargetPtr &target = problem.goalRegion()->graspTarget();
        std::cout << "target: " << target->describe() << "\n";
        for (const ApproachPart &part : target->approachParts())
            std::cout << "  " << part.source << ": " << part.primitive->describe() << " at "
                      << part.X_WP.translation().transpose() << " (weight " << part.weight << ")\n";
        const SceneObject &object = problem.collisionScene()->objects()[problem.goalRegion()->targetIndex()];
        double worst = 0.0;
        for (const Contact &c : grasp.contacts)
            worst = std::max(worst, object.meshes.empty() ? 0.0 : distanceToMesh(object, c.position));
        std::cout << "grasp: " << grasp.contacts.size() << " contacts, quality " << grasp.quality
                  << (grasp.forceClosure ? ", force closure" : "") << "; farthest contact from the mesh "
                  << worst * 1e3 << " mm\n";
        return grasp.forceClosure && worst < 1e-3;
    };
    return examples::runShapeExample(argc, argv, mesh);
}
