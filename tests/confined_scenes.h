/* Shelf scenes made on the fly for the post-grasp (lift clearance, retreat) tests. */
#ifndef OMPL_GRASP_TESTS_CONFINED_SCENES_H
#define OMPL_GRASP_TESTS_CONFINED_SCENES_H

#include <sstream>
#include <string>

#include "bundled_scenes.h"

namespace ompl_grasp_test
{
    /** MoveIt scene YAML of one shelf compartment open toward -x (front at x = 0.4), like motion_bench_maker's
        bookshelf: bottom board top at z 1.02, side walls at y = +-\a halfWidth, a can (h 0.14, r 0.03) standing at
        (\a canX, 0, 1.09), the top board's underside \a clearance above the can's top; the robot 0.55 m in front.
        \a canRadius changes the can. */
    inline std::string shelfSceneYaml(double clearance, double canX = 0.5, double halfWidth = 0.5,
                                      double canRadius = 0.03)
    {
        const double canTop = 1.02 + 0.14;
        const double topZ = canTop + clearance + 0.02;  // board centre (0.04 thick)
        const double wallH = topZ - 1.0;
        std::ostringstream os;
        auto box = [&os](const char *id, double sx, double sy, double sz, double x, double y, double z) {
            os << "    - header: {frame_id: base_link}\n      id: " << id << "\n      primitives:\n"
               << "        - type: box\n          dimensions: [" << sx << ", " << sy << ", " << sz << "]\n"
               << "      primitive_poses:\n        - position: [" << x << ", " << y << ", " << z << "]\n"
               << "          orientation: [0, 0, 0, 1]\n";
        };
        os << "world:\n  collision_objects:\n";
        os << "    - header: {frame_id: base_link}\n      id: Can\n      primitives:\n        - type: cylinder\n"
           << "          dimensions: [0.14, " << canRadius << "]\n      primitive_poses:\n        - position: [" << canX
           << ", 0, 1.09]\n          orientation: [0, 0, 0, 1]\n";
        box("shelf_bottom", 1.2, 2 * halfWidth, 0.04, 1.0, 0.0, 1.0);
        box("shelf_top", 1.2, 2 * halfWidth, 0.04, 1.0, 0.0, topZ);
        box("side_left", 1.2, 0.04, wallH, 1.0, -halfWidth, 1.0 + wallH / 2);
        box("side_right", 1.2, 0.04, wallH, 1.0, halfWidth, 1.0 + wallH / 2);
        os << "ompl_grasp:\n  base_pose: [-0.15, 0, 0.75, 0]\n  target: Can\n  start: [0, -1.9, 0, 3.0, 0, 0, 0]\n";
        return os.str();
    }

    /** The shelf scene written to the test temp directory (file name from the parameters). */
    inline std::string shelfScene(double clearance, double canX = 0.5, double halfWidth = 0.5, double canRadius = 0.03)
    {
        std::ostringstream name;
        name << "shelf_" << clearance << "_" << canX << "_" << halfWidth << "_" << canRadius << ".yaml";
        return writeTemp(name.str(), shelfSceneYaml(clearance, canX, halfWidth, canRadius));
    }
}  // namespace ompl_grasp_test

#endif
