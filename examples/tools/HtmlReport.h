/* ompl_grasp tools: a self-contained HTML page showing one planning run in 3D (three.js). */
#ifndef OMPL_GRASP_EXAMPLES_TOOLS_HTML_REPORT_H
#define OMPL_GRASP_EXAMPLES_TOOLS_HTML_REPORT_H

#include <string>

#include "PlanRecord.h"

namespace ompl_grasp
{
    namespace tools
    {
        /** \brief Write \a record as ONE self-contained HTML page to \a path (overwritten).

            The page needs no network: three.js (three.min.js) and its OrbitControls (the non-module
            examples/js variant that attaches to the global THREE) are inlined in <script> tags. They are
            read at run time from the directory named by the environment variable OMPL_GRASP_THREEJS_DIR,
            else /usr/share/javascript/three (Debian's libjs-three): <dir>/three.min.js and
            <dir>/examples/js/controls/OrbitControls.js (or <dir>/OrbitControls.js).

            The page shows, in the world frame W with z up (m):
            - the scene objects (record.objects; every ShapeType as a mesh, the target highlighted),
            - the robot's collision primitives (record.links) animated along the trajectory with play/pause
              and a time slider; poses X_WS are embedded as position + unit quaternion rounded to 1e-4 and
              subsampled to at most 30 frames per second of trajectory time (the last sample is always
              kept); the page interpolates between the kept frames,
            - the grasp's contacts (record.grasp.contacts, world frame) as small spheres with arrows along
              the normal, which points into the object (the arrow tip is at the contact),
            - the planner tree (record.treePoints, positions of the grasp frame in W) as points; more than
              20000 points are thinned with a fixed stride (the panel says how many are shown),
            - for a failed plan (record.success false): the obstacles translucent, the target marked (a box
              around it, an arrow onto it), the robot at its start state when record.links has one pose each,
              and the grasps the goal region found (record.foundGrasps) as translucent hands with their grasp
              frames, so the page shows why no path was found; the view frames the objects and the robot,
            - a side panel: success/reason, robot, scene, target, planner, seed, plan time (s) with a stacked
              bar of its breakdown (RRT, approach, scoring, IK, other), grasp quality and scorer, contact
              count, path length (rad), execution duration vs its lower bound (s), physics result if run.

            Opening the page with "#t=<seconds>" appended to its address shows that time of the trajectory,
            paused. Numbers in the panel use 4 significant digits ("%.4g"); a non-finite value shows as "n/a".
            After its first frame the page sets the attribute data-status="ok" on <body> (or
            "error: <message>" for any JavaScript error) and data-render to the number of distinct colours
            it read back from the canvas, for automatic checks.

            Sampling rule: the trajectory has record.trajectory.points.size() = N samples; each
            record.links[i].X_WS must then have exactly N poses. With N = 0 (no trajectory) each link has 0
            poses (robot not drawn) or 1 pose (robot drawn static).

            Throws ompl_grasp::Error (message naming the field, e.g. "PlanRecord.links[2].X_WS: expected 50
            poses (one per trajectory sample), got 49") for: a link pose count that breaks the rule above;
            a shape that fails ShapeSpec::validate(); a non-finite pose, contact position/normal, tree
            point, found-grasp pose or sample time; a found-grasp link index not below links.size(); sample times that decrease; three.js files that are missing or
            unreadable; a \a path that cannot be written. */
        void writeHtmlReport(const PlanRecord &record, const std::string &path);
    }  // namespace tools
}  // namespace ompl_grasp

#endif
