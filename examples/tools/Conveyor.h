/* ompl_grasp tools: the conveyor sorting cell of ompl_grasp_conveyor (issue 16): a seeded stream of objects on a
   moving belt, each identified from its geometry (ObjectAbstractor), intercepted on the move (planInterception),
   carried with the object attached to the hand to the bin of its category, released, and the arm returned to its
   ready pose. Units: m, s, rad; frames: the scene's world W. */
#ifndef OMPL_GRASP_EXAMPLES_TOOLS_CONVEYOR_H
#define OMPL_GRASP_EXAMPLES_TOOLS_CONVEYOR_H

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <ompl/util/RandomNumbers.h>

#include <ompl_grasp/ompl_grasp.h>

#include "tools/PlanRecord.h"

namespace ompl_grasp
{
    namespace tools
    {
        /** \brief The first interception time tried aims at the belt point this far (m) upstream of the one nearest the
            robot base (no earlier than 3 s after planning starts). */
        constexpr double kPickLead = 0.3;

        /** \brief Largest number of objects one run may ask for (--objects). */
        constexpr int kMaxConveyorObjects = 10000;

        /** \brief Settings of the stream generator (generateStream()). */
        struct StreamOptions
        {
            int count = 3;              ///< objects (> 0)
            /** \brief Centre-to-centre spacing (m) of consecutive objects along the belt, uniform in
                [minSpacing, maxSpacing]; the first object enters at t = 0. */
            double minSpacing = 0.5;
            double maxSpacing = 1.0;
            /** \brief Also draw the bundled meshes (a quarter of the objects, uniform among kStreamMeshes), read from
                \a meshDir (--meshes). */
            bool meshes = false;
            std::string meshDir;
        };

        /** \brief One bundled mesh of the stream (scenes/objects/<name>.obj, frame at its bottom centre) and the
            category it should be sorted into. */
        struct StreamMesh
        {
            const char *name;
            const char *category;
        };
        /** \brief The scanned can (cylinder), the soap bar (box: a rounded bar), the bottle and the mug (other). */
        constexpr StreamMesh kStreamMeshes[] = {
            {"scanned_can", "cylinder"}, {"soap", "box"}, {"bottle", "other"}, {"mug", "other"}};

        /** \brief One object of the stream, as the generator made it (its ground truth). Frame O: centred on the
            object (box, cylinder, sphere centre), z up; the object stands on the belt with its bottom at the
            conveyor's entry point when it enters. */
        struct StreamObject
        {
            int index = 0;
            std::string id;              ///< scene id, "object_<index>"
            std::string trueCategory;    ///< "box", "cylinder", "sphere" (or "other" for a mesh)
            ShapeSpec shape;             ///< the true shape in O (m); for a mesh its bounding box
            std::string mesh;            ///< name of the bundled mesh (kStreamMeshes), "" for a primitive
            /** \brief rad, about world z, from the belt-aligned pose (a box's y axis, its longer horizontal side,
                along the belt direction). */
            double yaw = 0.0;
            double height = 0.0;         ///< m, its extent along z (the bottom is height / 2 below O)
            double spacing = 0.0;        ///< m, from the previous object's centre (0 for the first)
            double entryTime = 0.0;      ///< s, when its centre passes the entry point
            TriangleMesh surface;        ///< its surface in O: what the identification sees
        };

        /** \brief Largest yaw (rad) of a box from its belt-aligned pose: boxes ride a guided belt with their longer
            side along it (the library's box grasps on the belt fail for most yaws: 0 of 3 seeds at 0.4 and 0.8 rad,
            3 of 3 aligned; docs/BENCHMARKS.md "Conveyor sorting"). */
        constexpr double kBoxYawJitter = 0.05;

        /** \brief The generator: categories uniform among box, cylinder, sphere; sizes inside the BH8-280's range
            (docs/ROBOT.md "Object sizes"): box shortest side 0.045-0.065 m (across the belt), the other side 1-1.3x
            that (at most 0.075 m, along the belt), height 0.08-0.12 m, yaw uniform within kBoxYawJitter; cylinder diameter 0.045-0.075 m, height 0.08-0.13 m; sphere
            diameter 0.055-0.075 m; with StreamOptions::meshes a quarter are bundled meshes (random yaw); spacing uniform in [minSpacing, maxSpacing] at \a beltSpeed (m/s) gives the
            entry times. Every draw from \a rng (seeded from --seed: same seed, same stream). Throws Error for
            count <= 0 or above kMaxConveyorObjects, bad spacing or speed. */
        std::vector<StreamObject> generateStream(const StreamOptions &options, double beltSpeed, ompl::RNG &rng);

        /** \brief A closed, outward-wound triangle mesh of \a shape (box, cylinder, sphere; m, its own frame).
            Throws Error for other types. */
        TriangleMesh primitiveSurface(const ShapeSpec &shape);

        /** \brief What the identification (ObjectAbstractor on the object's surface) made of an object. */
        struct Identification
        {
            std::string category;     ///< box, cylinder, sphere (a primitive with its own bin), or "other"
            std::string fitted;       ///< the abstraction's best category ("ellipsoid", "polyhedron", "2 parts", ...)
            ShapeSpec shape;          ///< the fitted primitive (m) in frame P (when a single primitive part)
            Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();  ///< its pose in O
            bool primitive = false;   ///< a single primitive part (else the surface mesh is the planning target)
            double fitRms = 0.0;      ///< m
            double size = 0.0;        ///< m, largest extent
            double time = 0.0;        ///< s, wall time of the abstraction
        };

        /** \brief Relabel the axes of a fitted box (pose \a X_OP in O, z of O up) so that its axis nearest the
            vertical is its z (pointing up), right-handed: the same geometry. The approach rules of the library grasp a
            box with a horizontal z much worse than the same box labelled upright (measured on scenes/conveyor.yaml:
            0 of 3 seeds against 3 of 3), and the abstraction labels a box's axes in any order. */
        void makeBoxUpright(ShapeSpec &box, Eigen::Isometry3d &X_OP);

        /** \brief Standard deviation (m, per axis) of the simulated scan's noise (identifyObject). */
        constexpr double kScanNoise = 0.0005;

        /** \brief A simulated scan of \a object: \a count points area-uniform on its true surface (frame O) plus
            Gaussian noise of \a noise m per axis, drawn from \a rng. */
        PointCloud scanObject(const StreamObject &object, std::size_t count, double noise, ompl::RNG &rng);

        /** \brief Identify \a object from its geometry: the abstraction (ObjectAbstractor, AbstractionOptions with
            \a seed, 1500 points) of a scan of it (scanObject(), kScanNoise, an ompl::RNG seeded with \a seed), the
            category named from the result (never from the generator's ground truth). */
        Identification identifyObject(const StreamObject &object, std::uint32_t seed);

        /** \brief A bin of the scene: object `bin_<category>`; the drop zone is its world bounding box. */
        struct Bin
        {
            std::string id;
            std::string category;
            Eigen::Vector3d lower = Eigen::Vector3d::Zero(), upper = Eigen::Vector3d::Zero();  ///< m, world box
        };

        /** \brief Settings of a run (the ompl_grasp_conveyor command line). */
        struct ConveyorOptions
        {
            std::string robot;             ///< URDF
            std::string scene;             ///< scene YAML with an ompl_grasp.conveyor block and bin_* objects
            double beltSpeed = 0.1;        ///< m/s, (0, kMaxTargetSpeed]
            StreamOptions stream;
            double timeLimit = 5.0;        ///< s, wall-time limit of each interception (--time)
            /** \brief The interception's planner (makePlanner() names; --planner). Planners other than BiGraspRRT
                plan without the near swept volume (InterceptionOptions::nearSweep = 0), as ompl_grasp_plan does.
                Default RRTConnect (with the GraspGoalRegion): on scenes/conveyor.yaml it intercepted every object the
                arm was free for, where BiGraspRRT missed about 1 in 4 of the boxes (no grasp of boxes 0.06-0.065 m
                wide and 0.10-0.12 m tall with its near swept volume; docs/BENCHMARKS.md "Conveyor sorting"). */
            std::string planner = "RRTConnect";
            double modelledAttemptTime = 0.0;  ///< s, > 0: the modelled planning clock (also for carry / return plans)
            double motionPlanTime = 1.0;   ///< s, time limit of each carry / return RRTConnect plan
            /** \brief The carry and the return are certified collision-free (CertifiedMotionValidator, the held
                object attached for the carry) with this clearance (m) from the scene; < 0: discrete checks at the
                problem's validity resolution only. 0 by default: 2 and 5 mm found no carry for some boxes and
                sorted no more (docs/BENCHMARKS.md "Conveyor sorting"). */
            double certifyMargin = 0.0;
            /** \brief Fractions (0, 1] of the URDF velocity limits and of armAccelerationLimits() the carry runs at
                (the object in the hand; the pick and the return run at the full limits). */
            double carryVelocityScale = 1.0, carryAccelerationScale = 1.0;
            /** \brief m/s, the held object's centre at most this fast in the carry (the carry's whole path slowed in
                time: velocity limits by the ratio, accelerations by its square; --max-carry-speed); 0 (default): no
                limit. 1 m/s kept the spheres that flew out at 1.6 m/s but sorted no more in all (docs/BENCHMARKS.md
                "Conveyor sorting"). */
            double maxCarrySpeed = 0.0;
            /** \brief Replay every pick in MuJoCo (--validate-physics; replayConveyorCycle()): an object counts as
                sorted only when it comes to rest in the bin of its true category. */
            bool validatePhysics = false;
            /** \brief After every release the arm returns to its ready pose (--return-to-ready). Default false, the
                direct cycle: when the next object is already on the belt as the release ends (or there is no path
                back), the next pick starts where the release left the arm, over the bin; otherwise it returns (an
                object that could not be placed always gets the return). */
            bool returnToReady = false;
            /** \brief Keep each cycle's trajectories (ObjectRecord::motion) for conveyorAnimation() (--html). */
            bool keepMotion = false;
        };

        /** \brief One picked object's motion on the run clock (ConveyorOptions::keepMotion). */
        struct CycleMotion
        {
            bool kept = false;
            Trajectory pick, rest;   ///< the pick (transfer ... raise) and the rest (carry ... return)
            double pickStart = 0.0;  ///< s, run clock of the pick's t = 0
            double carryWait = 0.0;  ///< s the arm holds between them
            double graspTime = 0.0;  ///< s, run clock: the hand closed (the object leaves the belt)
            double releaseEnd = 0.0; ///< s, run clock: the hand opened
            /** \brief The true object frame O in the grasp frame while held (as at the end of the close). */
            Eigen::Isometry3d X_GO = Eigen::Isometry3d::Identity();
            /** \brief Where it lies after the release without physics (m, world): its pose at the release moved
                down onto the bin's floor, or where it was released when there is no bin below. */
            Eigen::Isometry3d X_WOplaced = Eigen::Isometry3d::Identity();
        };

        /** \brief What the MuJoCo replay of one cycle saw (replayConveyorCycle()). */
        struct CyclePhysics
        {
            bool checked = false;
            /** \brief "sorted" (in the bin of its true category at the end: its centre inside the bin's box, at rest
                or touching the bin), "misplaced" (in another bin), "dropped" (anywhere else), "not picked up",
                "robot hit" (it landed in the right bin but a robot link touched the scene on the way), "unstable"
                (the simulation failed). */
            std::string outcome;
            std::string reason;   ///< what happened, in a sentence ("" for sorted)
            std::string bin;      ///< the bin it came to rest in ("" when none)
            bool lifted = false;  ///< it rose with the hand
            bool atRest = false;
            double drift = 0.0;   ///< m, in the grasp frame while held
            std::string hitWhileHeld;  ///< scene object the held object touched ("" none)
            std::string robotHit;      ///< "<link> on <object>" ("" none)
            Eigen::Vector3d finalPosition = Eigen::Vector3d::Zero();  ///< m, world, object centre at the end
            double simulatedTime = 0.0;  ///< s
            double simStart = 0.0;       ///< s, run clock of the simulation's t = 0
            double wallTime = 0.0;       ///< s
            double traceInterval = 0.05; ///< s
            std::vector<Eigen::Isometry3d> trace;  ///< object pose every traceInterval from simStart
        };

        /** \brief Seconds of one object's cycle per phase. */
        struct PhaseTimes
        {
            double plan = 0.0;       ///< interception planning (modelled clock when set)
            double wait = 0.0;       ///< arm at rest after planning, before it starts
            double transfer = 0.0, preshape = 0.0, approach = 0.0, close = 0.0, lift = 0.0;  ///< lift incl. retreat / raise
            double carry = 0.0, release = 0.0, back = 0.0;  ///< back: the return to the ready pose (hand reset incl.)
            double carryPlan = 0.0, returnPlan = 0.0;  ///< wall time of those plans (made while the arm moves)
            void add(const PhaseTimes &o);
        };

        /** \brief One object's outcome. */
        struct ObjectRecord
        {
            StreamObject object;
            Identification identified;
            std::string outcome;        ///< "sorted", "misplaced", "missed", "dropped"
            std::string reason;         ///< why missed / dropped ("" when placed)
            std::string bin;            ///< bin it was placed in ("" when not placed)
            bool picked = false;        ///< grasped and lifted
            bool placed = false;        ///< released above a bin (its centre inside the bin's footprint)
            double cycleStart = 0.0;    ///< s, run clock: the arm free and the object on the belt
            double cycleEnd = 0.0;      ///< s, run clock: the arm back at its ready pose
            double interceptionTime = 0.0;  ///< s, run clock: arm at the pre-grasp
            double graspTime = 0.0;     ///< s, run clock
            int attempts = 0;           ///< interception attempts
            double planTimeWall = 0.0;  ///< s, measured wall time of the interception planning
            Eigen::Vector3d pickPosition = Eigen::Vector3d::Zero();  ///< m, object centre at the interception
            /** \brief s, the arm's motion (the arm phases of the pick, carry and return) and its velocity-limited lower
                bound (TrajectoryPhase::lowerBound: per straight segment the slowest joint at its velocity limit) on
                the same paths. */
            double armMotion = 0.0, armLowerBound = 0.0;
            PhaseTimes phases;
            CyclePhysics physics;  ///< with ConveyorOptions::validatePhysics and a pick
            /** \brief Object frame O (true shape) when its centre passes the belt's entry point (world). */
            Eigen::Isometry3d X_WOentry = Eigen::Isometry3d::Identity();
            CycleMotion motion;    ///< with ConveyorOptions::keepMotion and a pick
        };

        /** \brief The whole run. */
        struct ConveyorReport
        {
            std::string robot, scene, planner;
            unsigned int seed = 1;
            bool returnToReady = false;
            double beltSpeed = 0.0;
            double modelledAttemptTime = 0.0;
            std::vector<Bin> bins;
            std::vector<ObjectRecord> objects;
            /** \brief sorted: with validatePhysics, the objects physics saw come to rest in the right bin (the
                released-over-the-bin count is then sortedKinematic), else those released over the right bin. */
            int attempted = 0, picked = 0, sorted = 0;
            bool physics = false;
            int sortedKinematic = 0;
            double physicsWallTime = 0.0;  ///< s, of all replays
            // for conveyorAnimation(): the cell, the robot's geometry, its rest state and the belt
            std::vector<SceneObject> cell;
            CollisionScenePtr robotScene;
            ArmVector ready = ArmVector::Zero();
            Eigen::VectorXd travelHand;
            Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s of the belt
            double beltEnd = 0.0;  ///< m from the entry along the belt
            double duration = 0.0;      ///< s, run clock at the end of the last cycle
            double cycleTimeMean = 0.0; ///< s, mean cycle of the picked objects
            double armMotion = 0.0, armLowerBound = 0.0;  ///< s, summed over the objects (ObjectRecord)
            double picksPerMinute = 0.0;
            int identificationMismatches = 0;
            PhaseTimes totals;
            double wallTime = 0.0;      ///< s, of the whole run (setup included)
        };

        /** \brief The bins of \a scene (objects named bin_<category>). Throws Error naming the scene when there is
            none. */
        std::vector<Bin> findBins(const Scene &scene);

        /** \brief Everything the replay of one picked object's cycle needs. The simulation starts \a lead s
            before the pick trajectory (the object settles on the belt), with the object at its true shape and pose
            then; the arm follows \a pick, holds its last state for \a carryWait s, then follows \a rest (carry,
            release, hand reset, return). */
        struct CycleReplay
        {
            const RobotModel *model = nullptr;
            std::vector<SceneObject> scene;  ///< the cell without the object
            std::string belt;                ///< scene id of the belt
            Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s of the belt
            Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object frame O at the pick's t = 0
            const Trajectory *pick = nullptr;
            const Trajectory *rest = nullptr;
            double carryWait = 0.0;          ///< s
            double lead = 0.2;               ///< s
            double pickStart = 0.0;          ///< s, run clock of the pick's t = 0
        };

        /** \brief Replay one cycle in MuJoCo (replayPickAndPlace(), the belt moving) and judge where the object came
            to rest against \a bins. Throws Error when the tools were built without MuJoCo. */
        CyclePhysics replayConveyorCycle(const CycleReplay &cycle, const StreamObject &object,
                                         const std::vector<Bin> &bins);

        /** \brief Run the cell. The caller seeded ompl::RNG. Throws Error for bad input (files, no conveyor block,
            no bins, bad options). */
        ConveyorReport runConveyor(const ConveyorOptions &options);

        /** \brief The whole run as one animated PlanRecord for writeHtmlReport(): the robot on the run clock
            (sampled every \a frameInterval s), the cell's objects static, every stream object as a moving part
            named "object:<id> (<category>)": on the belt, in the hand, then where physics saw it (its trace) or, without
            physics, on the floor of the bin it was released over; hidden (far below) before it enters and after it
            leaves the belt. Needs a run with ConveyorOptions::keepMotion; throws Error otherwise. */
        PlanRecord conveyorAnimation(const ConveyorReport &report, double frameInterval = 0.1);

        /** \brief One line per object and the totals (terminal output). */
        std::string conveyorSummary(const ConveyorReport &report);
        /** \brief The JSON document (docs/CLI.md "ompl_grasp_conveyor"). */
        std::string conveyorJson(const ConveyorReport &report);
    }  // namespace tools
}  // namespace ompl_grasp

#endif
