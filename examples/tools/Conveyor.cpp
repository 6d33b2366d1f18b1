/* ompl_grasp tools: the conveyor sorting cell (runConveyor): per object, interception, carry with the object attached,
   release above its bin, return to the ready pose; the run's report as text and JSON. */
#include "tools/Conveyor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include "tools/PlanRunner.h"
#include "tools/SolveClock.h"

namespace ompl_grasp
{
    namespace tools
    {
        void PhaseTimes::add(const PhaseTimes &o)
        {
            plan += o.plan, wait += o.wait, transfer += o.transfer, preshape += o.preshape, approach += o.approach;
            close += o.close, lift += o.lift, carry += o.carry, release += o.release, back += o.back;
            carryPlan += o.carryPlan, returnPlan += o.returnPlan;
        }

        std::vector<Bin> findBins(const Scene &scene)
        {
            std::vector<Bin> bins;
            for (const SceneObject &o : scene.objects)
            {
                if (o.id.rfind("bin_", 0) != 0 || o.id.size() <= 4)
                    continue;
                Bin b;
                b.id = o.id;
                b.category = o.id.substr(4);
                b.lower = Eigen::Vector3d::Constant(1e9);
                b.upper = Eigen::Vector3d::Constant(-1e9);
                for (const ScenePrimitive &p : o.primitives)
                {
                    // world box of the primitive's bounding sphere: bins are built from axis-aligned boxes, whose
                    // corners give the exact box
                    if (p.shape.type == ShapeType::Box)
                    {
                        for (int k = 0; k < 8; ++k)
                        {
                            const Eigen::Vector3d c((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
                            const Eigen::Vector3d d(p.shape.dimensions[0], p.shape.dimensions[1], p.shape.dimensions[2]);
                            const Eigen::Vector3d w = p.X_WS * c.cwiseProduct(d);
                            b.lower = b.lower.cwiseMin(w), b.upper = b.upper.cwiseMax(w);
                        }
                    }
                    else
                    {
                        const double r = boundingRadius(p.shape);
                        b.lower = b.lower.cwiseMin(p.X_WS.translation() - Eigen::Vector3d::Constant(r));
                        b.upper = b.upper.cwiseMax(p.X_WS.translation() + Eigen::Vector3d::Constant(r));
                    }
                }
                if (o.primitives.empty())
                    throwError("scene ", scene.source, ": bin '", o.id, "' must be made of primitives (boxes)");
                bins.push_back(b);
            }
            if (bins.empty())
                throwError("scene ", scene.source, ": no bins (objects named bin_<category>, e.g. bin_box, bin_cylinder, "
                           "bin_sphere, bin_other; scenes/README.md)");
            return bins;
        }

        namespace
        {

            /** Validity of the arm carrying an attached object: joint limits, the robot (inCollision on a scene in
                which the held object is Ignored) and the held object against the scene and the robot links that did
                not touch it at attaching. Single-threaded (one CollisionData), like RRTConnect. */
            class HoldingChecker : public ompl::base::StateValidityChecker
            {
            public:
                HoldingChecker(const ompl::base::SpaceInformationPtr &si, CollisionScenePtr scene, AttachedObject held,
                               Eigen::VectorXd hand)
                  : ompl::base::StateValidityChecker(si)
                  , scene_(std::move(scene))
                  , held_(std::move(held))
                  , hand_(std::move(hand))
                  , data_(*scene_)
                {
                }
                bool isValid(const ompl::base::State *state) const override
                {
                    ArmStateSpace::copyToArm(state, q_);
                    return isValid(q_);
                }
                bool isValid(const ArmVector &q) const
                {
                    return scene_->robot()->withinArmLimits(q) &&
                           !inCollisionHolding(*scene_, data_, held_, q, hand_, true);
                }

            private:
                CollisionScenePtr scene_;
                AttachedObject held_;
                Eigen::VectorXd hand_;
                mutable CollisionData data_;
                mutable ArmVector q_ = ArmVector::Zero();
            };

            using MotionValidatorFactory =
                std::function<ompl::base::MotionValidatorPtr(const ompl::base::SpaceInformationPtr &)>;

            /** RRTConnect from \a from to \a to under \a checker (its segments checked by the motion validator
                \a makeValidator returns, when given), simplified; the joint-space polyline, or empty with \a reason. */
            std::vector<ArmVector> planMotion(const GraspProblem &problem, const ompl::base::StateValidityCheckerPtr &checker,
                                              const ArmVector &from, const ArmVector &to, double timeLimit,
                                              std::string &reason, const MotionValidatorFactory &makeValidator = {})
            {
                const auto &base = problem.spaceInformation();
                ompl::geometric::SimpleSetup ss(base->getStateSpace());
                ss.setStateValidityChecker(checker);
                if (makeValidator)
                    ss.getSpaceInformation()->setMotionValidator(makeValidator(ss.getSpaceInformation()));
                ss.getSpaceInformation()->setStateValidityCheckingResolution(
                    base->getStateValidityCheckingResolution());
                ompl::base::ScopedState<> start(base->getStateSpace()), goal(base->getStateSpace());
                ArmStateSpace::copyFromArm(from, start.get());
                ArmStateSpace::copyFromArm(to, goal.get());
                if (!checker->isValid(start.get()))
                {
                    reason = "its start is in collision or outside the joint limits";
                    return {};
                }
                if (!checker->isValid(goal.get()))
                {
                    reason = "its goal is in collision or outside the joint limits";
                    return {};
                }
                ss.setStartAndGoalStates(start, goal);
                ss.setPlanner(std::make_shared<ompl::geometric::RRTConnect>(ss.getSpaceInformation()));
                if (ss.solve(timeLimit) != ompl::base::PlannerStatus::EXACT_SOLUTION)
                {
                    reason = "RRTConnect found no path within " + std::to_string(timeLimit) + " s";
                    return {};
                }
                ss.simplifySolution(0.2);
                std::vector<ArmVector> path;
                for (const ompl::base::State *s : ss.getSolutionPath().getStates())
                    path.push_back(ArmStateSpace::toArm(s));
                return path;
            }

            double phaseLength(const Trajectory &t, const std::string &name)
            {
                double sum = 0.0;
                for (const TrajectoryPhase &p : t.phases)
                    if (p.name == name)
                        sum += p.end - p.start;
                return sum;
            }

            /** Where the object is first intercepted: the belt point nearest the robot's shoulder (the base), as a
                distance along the belt from the entry (m). */
            double pickDistance(const ConveyorSpec &c, const Eigen::Vector3d &base)
            {
                return c.direction.dot(base - c.entry);
            }
        }  // namespace

        ConveyorReport runConveyor(const ConveyorOptions &options)
        {
            const auto wall0 = std::chrono::steady_clock::now();
            if (!(options.beltSpeed > 0.0) || !std::isfinite(options.beltSpeed) || options.beltSpeed > kMaxTargetSpeed)
                throwError("--belt-speed: expected a finite speed in (0, ", kMaxTargetSpeed, "] m/s, got ",
                           options.beltSpeed);
            if (!(options.timeLimit > 0.0) || !std::isfinite(options.timeLimit))
                throwError("--time: expected a finite number of seconds > 0, got ", options.timeLimit);
            if (!(options.maxCarrySpeed >= 0.0) || !std::isfinite(options.maxCarrySpeed))
                throwError("--max-carry-speed: expected a finite speed >= 0 (m/s; 0: no limit), got ",
                           options.maxCarrySpeed);
            for (double scale : {options.carryVelocityScale, options.carryAccelerationScale})
                if (!(scale > 0.0) || !(scale <= 1.0))
                    throwError("--carry-scale: expected fractions in (0, 1] of the velocity and acceleration limits, got ",
                               options.carryVelocityScale, ",", options.carryAccelerationScale);
            if (!(options.modelledAttemptTime >= 0.0) || !std::isfinite(options.modelledAttemptTime))
                throwError("--modelled-attempt-time: expected a finite number of seconds >= 0, got ",
                           options.modelledAttemptTime);
            {
                const auto &names = plannerNames();
                if (std::find(names.begin(), names.end(), options.planner) == names.end())
                {
                    std::string known;
                    for (const std::string &n : names)
                        known += (known.empty() ? "" : ", ") + n;
                    throwError("--planner: unknown planner '", options.planner, "' (known: ", known, ")");
                }
            }
            const auto scene = std::make_shared<Scene>(loadScene(options.scene));
            if (!scene->conveyor)
                throwError("scene ", options.scene, ": no belt (add ompl_grasp: conveyor: {belt: ID, direction: [dx, dy, "
                           "dz], entry: [x, y, z]}, scenes/README.md)");
            const ConveyorSpec belt = *scene->conveyor;
            ConveyorReport report;
            report.robot = options.robot;
            report.scene = options.scene;
            report.seed = ompl::RNG::getSeed();
            report.beltSpeed = options.beltSpeed;
            report.modelledAttemptTime = options.modelledAttemptTime;
            report.planner = options.planner;
            report.returnToReady = options.returnToReady;
            report.bins = findBins(*scene);
            const Eigen::Vector3d velocity = belt.direction * options.beltSpeed;

            // the belt's downstream end: the farthest corner of its primitives along the direction (from the entry)
            double beltEnd = 0.0;
            for (const ScenePrimitive &p : scene->object(belt.belt).primitives)
            {
                const double r = p.shape.type == ShapeType::Box ? 0.0 : boundingRadius(p.shape);
                for (int k = 0; k < 8; ++k)
                {
                    Eigen::Vector3d c = Eigen::Vector3d::Zero();
                    if (p.shape.type == ShapeType::Box)
                        c = Eigen::Vector3d((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5)
                                .cwiseProduct(Eigen::Vector3d(p.shape.dimensions[0], p.shape.dimensions[1],
                                                              p.shape.dimensions[2]));
                    beltEnd = std::max(beltEnd, belt.direction.dot(p.X_WS * c - belt.entry) + r);
                }
            }

            report.cell = scene->objects;
            report.velocity = velocity;
            report.beltEnd = beltEnd;
            const double beltYaw = std::atan2(belt.direction.y(), belt.direction.x()) - std::acos(0.0);
            ompl::RNG streamRng;  // seeded from the global seed (--seed): the same stream for the same seed
            const std::vector<StreamObject> stream = generateStream(options.stream, options.beltSpeed, streamRng);
            ompl::RNG ikRng;
            const bool modelled = options.modelledAttemptTime > 0.0;
            double clock = 0.0;  // run clock (s): when the arm is next free
            // where the arm waits between cycles: the ready pose (the scene's start), or with the direct cycle the
            // place pose of the last object placed (its arm joints only: 6 or 7 values)
            std::optional<std::vector<double>> armAt;
            for (const StreamObject &object : stream)
            {
                ObjectRecord rec;
                rec.object = object;
                rec.identified = identifyObject(object, static_cast<std::uint32_t>(report.seed * 1000u + object.index));
                if (rec.identified.category != object.trueCategory)
                    ++report.identificationMismatches;
                ++report.attempted;
                const double tStart = std::max(clock, object.entryTime);
                rec.cycleStart = tStart;
                rec.cycleEnd = tStart;
                const double travelled = options.beltSpeed * (tStart - object.entryTime);
                // its pose as it enters: the object's y axis along the belt, then its own yaw
                rec.X_WOentry.translation() = belt.entry + Eigen::Vector3d(0, 0, object.height / 2);
                rec.X_WOentry.linear() =
                    Eigen::AngleAxisd(beltYaw + object.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
                auto missed = [&](const std::string &why) {
                    rec.outcome = "missed";
                    rec.reason = why;
                    report.objects.push_back(rec);
                };
                if (!std::isfinite(clock))
                {
                    missed("the arm did not get back to its ready pose after an earlier object");
                    continue;
                }
                if (travelled > beltEnd)
                {
                    std::ostringstream os;
                    os << "it left the belt (" << std::fixed << std::setprecision(2) << beltEnd
                       << " m past the entry) before the arm was free";
                    missed(os.str());
                    continue;
                }

                // the planning scene: the cell's objects and this one, as identified, at its pose now (time 0 of the
                // interception); the other objects on the belt are not modelled
                auto cellScene = std::make_shared<Scene>(*scene);
                cellScene->source = options.scene + " + " + object.id;
                Eigen::Isometry3d X_WO = rec.X_WOentry;
                X_WO.translation() += belt.direction * travelled;
                SceneObject target;
                target.id = object.id;
                if (rec.identified.primitive)
                    target.primitives.push_back(ScenePrimitive{rec.identified.shape, X_WO * rec.identified.X_OP});
                else
                    target.meshes.push_back(SceneMesh{std::make_shared<const TriangleMesh>(object.surface), X_WO, "",
                                                      Eigen::Vector3d::Ones()});
                cellScene->objects.push_back(target);
                cellScene->target = object.id;
                cellScene->targetVelocity = velocity;

                GraspProblem::Config cfg;
                cfg.robot = options.robot;
                cfg.scene = cellScene->source;
                cfg.sceneData = cellScene;
                cfg.target = object.id;
                if (armAt)
                    cfg.start = *armAt;
                std::unique_ptr<GraspProblem> problemPtr;
                try
                {
                    problemPtr = std::make_unique<GraspProblem>(cfg);
                    problemPtr->requireStartState();
                }
                catch (const Error &e)
                {
                    if (!armAt)
                        throw;  // the scene's own start: bad input
                    missed(std::string("the arm cannot start from where the last release left it: ") + e.what());
                    clock = std::numeric_limits<double>::infinity();
                    continue;
                }
                GraspProblem &problem = *problemPtr;
                const RobotModel &model = *problem.robotModel();
                if (!report.robotScene)
                {
                    report.robotScene = problem.collisionScene();
                    report.ready = problem.startState();
                    report.travelHand = problem.validityChecker()->handConfiguration();
                }
                const ArmVector ready = report.ready;

                InterceptionOptions io;
                io.modelledAttemptTime = options.modelledAttemptTime;
                if (options.planner != "BiGraspRRT")
                    io.nearSweep = 0.0;  // their paths end in the grasp state, inside that volume
                // aim at the belt point nearest the shoulder, a little upstream of it, no earlier than 3 s (a transfer)
                const double toPick = pickDistance(belt, model.basePose().translation()) - kPickLead - travelled;
                io.firstGuess = std::max(3.0, toPick / options.beltSpeed);
                std::vector<ompl::base::PlannerPtr> planners;
                auto allocate = [&](const ompl::base::SpaceInformationPtr &si) {
                    planners.push_back(makePlanner(options.planner, si));
                    return planners.back();
                };
                ExecutionOptions eo;
                eo.certify = CertifyMode::Off;  // a moving target: checked densely by planInterception instead
                auto build = [&](const GraspProblem &pr, const GraspResult &grasp, Trajectory &out, std::string &why) {
                    const Execution ex = computeExecution(pr, grasp, eo);
                    if (!ex.ok)
                    {
                        why = ex.reason;
                        return false;
                    }
                    out = ex.trajectory;
                    return true;
                };
                const InterceptionResult ir = planInterception(problem, allocate, options.timeLimit, io, build);
                const double planClock = modelled ? ir.modelledPlanTime : ir.planTime;
                rec.planTimeWall = ir.planTime;
                rec.attempts = static_cast<int>(ir.attempts.size());
                rec.phases.plan = planClock;
                if (!ir.success)
                {
                    rec.cycleEnd = tStart + planClock;
                    clock = rec.cycleEnd;
                    std::ostringstream os;
                    if (tStart > object.entryTime)
                        os << std::fixed << std::setprecision(2) << "the arm was busy for " << tStart - object.entryTime
                           << " s after it entered (" << travelled << " m along the belt); ";
                    missed(os.str() + "no interception: " + ir.reason);
                    continue;
                }
                rec.picked = true;
                ++report.picked;
                const Trajectory &pick = ir.trajectory;
                rec.interceptionTime = tStart + ir.interceptionTime;
                rec.graspTime = tStart + ir.graspTime;
                rec.pickPosition = ir.p_WO_interception;
                rec.phases.wait = ir.executionStart - planClock;
                rec.phases.transfer = phaseLength(pick, "transfer");
                rec.phases.preshape = phaseLength(pick, "preshape");
                rec.phases.approach = phaseLength(pick, "approach");
                rec.phases.close = phaseLength(pick, "close");
                rec.phases.lift = phaseLength(pick, "lift") + phaseLength(pick, "retreat") + phaseLength(pick, "raise");
                const double liftEnd = tStart + ir.executionStart + ir.executionDuration;
                rec.cycleEnd = liftEnd;

                // attach the object as it was when the hand closed (it moved with the belt until then)
                const TrajectoryPhase *close = pick.findPhase("close");
                const double tc = close ? close->end : pick.duration;
                const auto heldScene = problem.initialScene()
                                           ->withObjectTranslated(object.id, velocity * (ir.executionStart + tc))
                                           ->withObjectMode(object.id, ObjectMode::Ignored);
                const int objectIndex = heldScene->objectIndex(object.id);
                CollisionData cd(*heldScene);
                const AttachedObject held = attachObject(*heldScene, cd, objectIndex, model.graspFrame(),
                                                         pick.sample(tc), pick.sampleHand(tc));
                const ArmVector qLift = pick.points.back().q;
                const Eigen::VectorXd closedHand = pick.points.back().hand;
                RobotData rd(model);
                forwardKinematics(model, rd, qLift, closedHand);
                const Eigen::Isometry3d X_WG_lift = framePose(rd, model.graspFrame());
                const Eigen::Vector3d centreLift = held.geometryPose(0, X_WG_lift).translation();
                const ShapeSpec &heldShape = heldScene->objectGeometries()[held.geometries[0]].shape;
                const double radius = boundingRadius(heldShape);
                auto dropped = [&](const std::string &why) {
                    rec.outcome = "dropped";
                    rec.reason = why;
                };

                // the bin of the identified category, else bin_other
                const Bin *bin = nullptr;
                for (const Bin &b : report.bins)
                    if (b.category == rec.identified.category)
                        bin = &b;
                if (!bin)
                    for (const Bin &b : report.bins)
                        if (b.category == "other")
                            bin = &b;
                auto si = problem.spaceInformation();
                auto holding = std::make_shared<HoldingChecker>(si, heldScene, held, closedHand);
                // the scene after the release (the object is in the bin, not modelled) and the hands of the release
                const auto emptyScene = problem.initialScene()->withObjectMode(object.id, ObjectMode::Ignored);
                const Eigen::VectorXd travel = problem.validityChecker()->handConfiguration();
                CollisionData releaseData(*emptyScene);
                auto releaseFree = [&](const ArmVector &q) {
                    return !inCollision(*emptyScene, releaseData, q, ir.grasp.preshape) &&
                           !inCollision(*emptyScene, releaseData, q, travel);
                };
                ArmVector qPlace = ArmVector::Zero();
                bool placeFound = false;
                std::string why;
                if (!bin)
                    why = "no bin for category " + rec.identified.category + " and no bin_other";
                else
                {
                    // the object's centre above the bin's middle, its bounding sphere 3 cm above the rim; the grasp
                    // turned about world z through the object's centre (8 headings), the first one IK reaches with
                    // the arm and the held object free and the hand free to open (preshape, then the travel hand)
                    const Eigen::Vector3d mid = (bin->lower + bin->upper) / 2;
                    const Eigen::Vector3d centrePlace(mid.x(), mid.y(), bin->upper.z() + 0.03 + radius);
                    IkRequest req;
                    req.seed = &qLift;
                    req.analytic = &problem.goalRegion()->analyticIk();
                    req.reach = &problem.goalRegion()->armReach();
                    const double pi = std::acos(-1.0);
                    for (int k = 0; k < 8 && !placeFound; ++k)
                    {
                        const double psi = (k % 2 ? 1 : -1) * pi * ((k + 1) / 2) / 4.0;
                        Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
                        turn.linear() = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
                        req.X_WF = Eigen::Translation3d(centrePlace) * turn * Eigen::Translation3d(-centreLift) * X_WG_lift;
                        IkResult res;
                        if (solveIk(model, rd, req, ikRng, res) && holding->isValid(res.q) && releaseFree(res.q))
                            qPlace = res.q, placeFound = true;
                    }
                    if (!placeFound)
                        why = "no free arm configuration holds it above " + bin->id;
                }
                std::vector<ArmVector> carry;
                const auto carryT0 = std::chrono::steady_clock::now();
                if (placeFound)
                {
                    std::string reason;
                    MotionValidatorFactory certified;
                    if (options.certifyMargin >= 0.0)
                        certified = [&](const ompl::base::SpaceInformationPtr &s) {
                            CertifyOptions co;
                            co.safetyMargin = options.certifyMargin;
                            auto v = std::make_shared<CertifiedMotionValidator>(s, heldScene, closedHand, co);
                            v->attachObject(held, true);
                            return v;
                        };
                    carry = planMotion(problem, holding, qLift, qPlace, options.motionPlanTime, reason, certified);
                    if (carry.empty())
                        why = "carry to " + bin->id + ": " + reason;
                }
                rec.phases.carryPlan = secondsSince(carryT0);

                // after the release (or, with no carry, from the lift's end) back to the ready pose with the travel
                // hand (with the direct cycle only when there is time for it before the next object, below)
                const ArmVector qFrom = carry.empty() ? qLift : qPlace;
                std::vector<ArmVector> back;
                std::string returnWhy;
                {
                    auto free = std::make_shared<ArmValidityChecker>(si, emptyScene, travel);
                    const auto returnT0 = std::chrono::steady_clock::now();
                    MotionValidatorFactory certifiedReturn;
                    if (options.certifyMargin >= 0.0)
                        certifiedReturn = [&](const ompl::base::SpaceInformationPtr &s) {
                            CertifyOptions co;
                            co.safetyMargin = options.certifyMargin;
                            return std::make_shared<CertifiedMotionValidator>(s, emptyScene, travel, co);
                        };
                    back = planMotion(problem, free, qFrom, ready, options.motionPlanTime, returnWhy, certifiedReturn);
                    rec.phases.returnPlan = secondsSince(returnT0);
                }

                TrajectoryLimits limits;
                limits.maxVelocity = model.armVelocity();
                limits.maxAcceleration = armAccelerationLimits(model);
                TrajectoryBuilder tb(limits);
                // the carry, with the object in the hand, at its own (lower) limits
                TrajectoryLimits carryLimits = limits;
                carryLimits.maxVelocity *= options.carryVelocityScale;
                carryLimits.maxAcceleration *= options.carryAccelerationScale;
                if (!carry.empty() && options.maxCarrySpeed > 0.0)
                {
                    // the held object's centre no faster than maxCarrySpeed: the same path slowed in time (velocity
                    // limits by the ratio, accelerations by its square)
                    TrajectoryBuilder probe(carryLimits);
                    probe.addArmPath(carry, closedHand, "carry");
                    const Trajectory fast = probe.build();
                    double peak = 0.0;
                    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
                    for (std::size_t k = 0; k < fast.points.size(); ++k)
                    {
                        forwardKinematics(model, rd, fast.points[k].q, closedHand);
                        const Eigen::Vector3d c = held.geometryPose(0, framePose(rd, model.graspFrame())).translation();
                        if (k > 0)
                            peak = std::max(peak, (c - prev).norm() / (fast.points[k].t - fast.points[k - 1].t));
                        prev = c;
                    }
                    if (peak > options.maxCarrySpeed)
                    {
                        const double ratio = options.maxCarrySpeed / peak;
                        carryLimits.maxVelocity *= ratio;
                        carryLimits.maxAcceleration *= ratio * ratio;
                    }
                }
                tb.addArmPath({qLift}, closedHand, "start");
                const double speed = model.hand().closeSpeed;
                const GraspResult &grasp = ir.grasp;
                if (!carry.empty())
                {
                    tb.setLimits(carryLimits);
                    tb.addArmPath(carry, closedHand, "carry");
                    tb.setLimits(limits);
                    tb.addHandMotion(closedHand, grasp.preshape, speed, "release");
                    tb.addHandMotion(grasp.preshape, travel, speed, "hand_reset");
                    // the object drops from the open hand: placed when its centre is over the bin's footprint
                    forwardKinematics(model, rd, qPlace, closedHand);
                    const Eigen::Vector3d c = held.geometryPose(0, framePose(rd, model.graspFrame())).translation();
                    rec.placed = c.x() > bin->lower.x() && c.x() < bin->upper.x() && c.y() > bin->lower.y() &&
                                 c.y() < bin->upper.y();
                    if (rec.placed)
                    {
                        rec.bin = bin->id;
                        rec.outcome = bin->category == object.trueCategory ? "sorted" : "misplaced";
                        if (rec.outcome == "sorted")
                            ++report.sortedKinematic;
                    }
                    else
                        dropped("released outside " + bin->id);
                }
                else
                {
                    // nowhere to put it: it is put down where the lift ended (reported as dropped)
                    tb.addHandMotion(closedHand, grasp.preshape, speed, "release");
                    tb.addHandMotion(grasp.preshape, travel, speed, "hand_reset");
                    dropped(why);
                }
                // the direct cycle: when the next object is on the belt by the time the release ends (or there is no
                // way back), a placed object's arm stays over the bin and the next pick starts there; otherwise the
                // arm returns to its ready pose, which the interception starts from better (measured: starting from
                // the bin whenever the object enters during the return lost 6 of 60 at 0.2 m/s, docs/BENCHMARKS.md)
                bool direct = false;
                if (!options.returnToReady && !carry.empty())
                {
                    const double releaseEnd = tStart + ir.executionStart + pick.duration + tb.build().duration;
                    const auto next = static_cast<std::size_t>(object.index) + 1;
                    direct = back.empty() || (next < stream.size() && stream[next].entryTime <= releaseEnd);
                }
                if (!back.empty() && !direct)
                    tb.addArmPath(back, travel, "return");
                const Trajectory rest = tb.build();
                rec.phases.carry = phaseLength(rest, "carry");
                rec.phases.release = phaseLength(rest, "release") + phaseLength(rest, "hand_reset");
                rec.phases.back = phaseLength(rest, "return");
                for (const Trajectory *t : {&pick, &rest})
                    for (const TrajectoryPhase &p : t->phases)
                        if (p.armMotion)
                            rec.armMotion += p.end - p.start, rec.armLowerBound += p.lowerBound;
                // the carry and return are planned while the pick executes; the arm waits if they take longer
                const double carryPlanClock = modelled ? options.modelledAttemptTime : rec.phases.carryPlan;
                const double returnPlanClock =
                    direct ? 0.0 : (modelled ? options.modelledAttemptTime : rec.phases.returnPlan);
                if (direct)
                    rec.phases.returnPlan = 0.0;
                const double pickRun = ir.executionStart + ir.executionDuration - planClock;
                const double carryWait = std::max(0.0, carryPlanClock - pickRun);
                rec.phases.wait += carryWait + std::max(0.0, returnPlanClock - rec.phases.carry - rec.phases.release);
                rec.cycleEnd = tStart + planClock + rec.phases.wait + (pick.duration) + rest.duration;
                if (options.keepMotion)
                {
                    CycleMotion &mo = rec.motion;
                    mo.kept = true;
                    mo.pick = pick;
                    mo.rest = rest;
                    mo.pickStart = tStart + ir.executionStart;
                    mo.carryWait = carryWait;
                    mo.graspTime = mo.pickStart + tc;
                    const TrajectoryPhase *rel = rest.findPhase("release");
                    mo.releaseEnd = mo.pickStart + pick.duration + carryWait + (rel ? rel->end : 0.0);
                    forwardKinematics(model, rd, pick.sample(tc), pick.sampleHand(tc));
                    Eigen::Isometry3d X_WOclose = X_WO;
                    X_WOclose.translation() += velocity * (ir.executionStart + tc);
                    mo.X_GO = framePose(rd, model.graspFrame()).inverse() * X_WOclose;
                    forwardKinematics(model, rd, carry.empty() ? qLift : qPlace, closedHand);
                    mo.X_WOplaced = framePose(rd, model.graspFrame()) * mo.X_GO;
                    if (rec.placed && bin)
                        mo.X_WOplaced.translation().z() = bin->lower.z() + 0.01 + object.height / 2;
                }
                if (options.validatePhysics)
                {
                    CycleReplay cycle;
                    cycle.model = &model;
                    cycle.scene = scene->objects;
                    cycle.belt = belt.belt;
                    cycle.velocity = velocity;
                    cycle.X_WO = X_WO;
                    cycle.X_WO.translation() += velocity * ir.executionStart;
                    cycle.pick = &pick;
                    cycle.rest = &rest;
                    cycle.carryWait = carryWait;
                    cycle.pickStart = tStart + ir.executionStart;
                    rec.physics = replayConveyorCycle(cycle, object, report.bins);
                    report.physicsWallTime += rec.physics.wallTime;
                }
                if (direct)
                {
                    armAt = std::vector<double>(qPlace.data(), qPlace.data() + model.armDof());
                    clock = rec.cycleEnd;
                    report.objects.push_back(rec);
                    continue;
                }
                armAt.reset();  // back at the ready pose
                if (back.empty())
                {
                    // the arm cannot get back: the run stops here (every later object is missed)
                    rec.reason += (rec.reason.empty() ? "" : "; ") + std::string("no return path: ") + returnWhy;
                    report.objects.push_back(rec);
                    clock = std::numeric_limits<double>::infinity();
                    continue;
                }
                clock = rec.cycleEnd;
                report.objects.push_back(rec);
            }

            report.physics = options.validatePhysics;
            for (const ObjectRecord &r : report.objects)
                report.sorted += options.validatePhysics ? r.physics.outcome == "sorted" : r.outcome == "sorted";
            double cycles = 0.0;
            for (const ObjectRecord &r : report.objects)
            {
                report.totals.add(r.phases);
                report.armMotion += r.armMotion;
                report.armLowerBound += r.armLowerBound;
                if (r.picked)
                    cycles += r.cycleEnd - r.cycleStart;
                if (std::isfinite(r.cycleEnd))
                    report.duration = std::max(report.duration, r.cycleEnd);
            }
            report.cycleTimeMean = report.picked > 0 ? cycles / report.picked : 0.0;
            report.picksPerMinute = report.duration > 0.0 ? 60.0 * report.picked / report.duration : 0.0;
            report.wallTime = secondsSince(wall0);
            return report;
        }

        std::string conveyorSummary(const ConveyorReport &r)
        {
            std::ostringstream os;
            os << std::fixed << std::setprecision(2);
            os << "conveyor on " << r.scene << ", belt " << r.beltSpeed << " m/s, " << r.objects.size()
               << " objects, seed " << r.seed << ", planner " << r.planner;
            if (r.modelledAttemptTime > 0.0)
                os << ", modelled attempt time " << r.modelledAttemptTime << " s";
            os << "\n";
            for (const ObjectRecord &o : r.objects)
            {
                os << o.object.id << ": " << o.object.trueCategory;
                if (!o.object.mesh.empty())
                    os << " (" << o.object.mesh << ")";
                os << " identified as " << o.identified.category;
                if (o.identified.category != o.object.trueCategory)
                    os << " (MISMATCH, fitted " << o.identified.fitted << ")";
                os << ", " << o.outcome;
                if (!o.bin.empty())
                    os << " in " << o.bin;
                if (o.picked)
                    os << ", cycle " << o.cycleEnd - o.cycleStart << " s (plan " << o.phases.plan << ", wait "
                       << o.phases.wait << ", pick " << o.phases.transfer + o.phases.preshape + o.phases.approach +
                                                            o.phases.close + o.phases.lift
                       << ", carry " << o.phases.carry << ", release " << o.phases.release << ", return "
                       << o.phases.back << ")";
                if (!o.reason.empty())
                    os << ": " << o.reason;
                if (o.physics.checked)
                {
                    os << "; physics: " << o.physics.outcome;
                    if (!o.physics.bin.empty())
                        os << " in " << o.physics.bin;
                    if (!o.physics.reason.empty())
                        os << " (" << o.physics.reason << ")";
                }
                os << "\n";
            }
            int misplaced = 0, dropped = 0;
            for (const ObjectRecord &o : r.objects)
                misplaced += o.outcome == "misplaced", dropped += o.outcome == "dropped";
            if (r.physics)
                os << "physics (MuJoCo replay of every pick, " << r.physicsWallTime << " s): sorted " << r.sorted
                   << " of " << r.picked << " picked (" << r.sortedKinematic << " released over the right bin)\n";
            os << "attempted " << r.attempted << ", picked " << r.picked << ", sorted " << r.sorted << ", missed "
               << r.attempted - r.picked << ", identification mismatches " << r.identificationMismatches;
            if (misplaced + dropped > 0)
                os << " (picked but not sorted: " << misplaced << " misplaced, " << dropped << " dropped)";
            os << "\n";
            if (r.armLowerBound > 0.0)
                os << "arm motion " << r.armMotion << " s, velocity-limited lower bound " << r.armLowerBound
                   << " s on the same paths (ratio " << r.armMotion / r.armLowerBound << ")\n";
            os << "cycle time mean " << r.cycleTimeMean << " s, " << r.picksPerMinute << " picks per minute over "
               << r.duration << " s of belt time (wall time " << r.wallTime << " s)\n";
            return os.str();
        }

        namespace
        {
            nlohmann::json phasesJson(const PhaseTimes &p)
            {
                return {{"plan", p.plan},         {"wait", p.wait},         {"transfer", p.transfer},
                        {"preshape", p.preshape}, {"approach", p.approach}, {"close", p.close},
                        {"lift", p.lift},         {"carry", p.carry},       {"release", p.release},
                        {"return", p.back},       {"carry_plan", p.carryPlan}, {"return_plan", p.returnPlan}};
            }
        }  // namespace

        std::string conveyorJson(const ConveyorReport &r)
        {
            nlohmann::json j;
            j["robot"] = r.robot;
            j["scene"] = r.scene;
            j["seed"] = r.seed;
            j["belt_speed"] = r.beltSpeed;
            j["planner"] = r.planner;
            j["return_to_ready"] = r.returnToReady;
            j["modelled_attempt_time"] = r.modelledAttemptTime > 0.0 ? nlohmann::json(r.modelledAttemptTime) : nullptr;
            j["attempted"] = r.attempted;
            j["picked"] = r.picked;
            j["sorted"] = r.sorted;
            j["physics"] = r.physics;
            j["sorted_kinematic"] = r.physics ? r.sortedKinematic : r.sorted;
            j["physics_wall_time"] = r.physics ? nlohmann::json(r.physicsWallTime) : nullptr;
            j["identification_mismatches"] = r.identificationMismatches;
            j["missed"] = nlohmann::json::array();
            j["objects"] = nlohmann::json::array();
            for (const ObjectRecord &o : r.objects)
            {
                if (!o.picked)
                    j["missed"].push_back({{"object", o.object.id}, {"reason", o.reason}});
                nlohmann::json x;
                x["object"] = o.object.id;
                x["category_true"] = o.object.trueCategory;
                x["category_identified"] = o.identified.category;
                x["fitted"] = o.identified.fitted;
                x["fit_rms"] = o.identified.fitRms;
                x["size_identified"] = o.identified.size;
                x["identification_time"] = o.identified.time;
                if (o.object.mesh.empty())
                    x["shape_true"] = {{"type", shapeTypeName(o.object.shape.type)},
                                       {"dimensions", o.object.shape.dimensions}};
                else
                    x["shape_true"] = {{"type", "mesh"}, {"mesh", o.object.mesh}, {"extent", o.object.shape.dimensions}};
                x["arm_delay"] = o.cycleStart - o.object.entryTime;
                if (o.identified.primitive)
                    x["shape_identified"] = {{"type", shapeTypeName(o.identified.shape.type)},
                                             {"dimensions", o.identified.shape.dimensions}};
                x["entry_time"] = o.object.entryTime;
                x["outcome"] = o.outcome;
                x["reason"] = o.reason;
                x["picked"] = o.picked;
                x["placed"] = o.placed;
                x["bin"] = o.bin.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.bin);
                x["cycle_start"] = o.cycleStart;
                x["cycle_end"] = std::isfinite(o.cycleEnd) ? nlohmann::json(o.cycleEnd) : nullptr;
                x["cycle_time"] = o.picked ? nlohmann::json(o.cycleEnd - o.cycleStart) : nullptr;
                x["interception_time"] = o.picked ? nlohmann::json(o.interceptionTime) : nullptr;
                x["grasp_time"] = o.picked ? nlohmann::json(o.graspTime) : nullptr;
                x["pick_position"] = o.picked ? nlohmann::json({o.pickPosition.x(), o.pickPosition.y(), o.pickPosition.z()})
                                              : nullptr;
                x["plan_time"] = o.phases.plan;
                x["plan_time_wall"] = o.planTimeWall;
                x["interception_attempts"] = o.attempts;
                x["phases"] = phasesJson(o.phases);
                x["arm_motion"] = o.armMotion;
                x["arm_lower_bound"] = o.armLowerBound;
                if (o.physics.checked)
                {
                    const CyclePhysics &p = o.physics;
                    x["physics"] = {{"outcome", p.outcome},
                                    {"reason", p.reason},
                                    {"bin", p.bin.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.bin)},
                                    {"lifted", p.lifted},
                                    {"at_rest", p.atRest},
                                    {"drift", p.drift},
                                    {"hit_while_held", p.hitWhileHeld.empty() ? nlohmann::json(nullptr)
                                                                              : nlohmann::json(p.hitWhileHeld)},
                                    {"robot_hit", p.robotHit.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.robotHit)},
                                    {"final_position", {p.finalPosition.x(), p.finalPosition.y(), p.finalPosition.z()}},
                                    {"simulated_time", p.simulatedTime},
                                    {"wall_time", p.wallTime}};
                }
                else
                    x["physics"] = nullptr;
                j["objects"].push_back(x);
            }
            j["cycle_time_mean"] = r.cycleTimeMean;
            j["picks_per_minute"] = r.picksPerMinute;
            j["duration"] = r.duration;
            j["phase_totals"] = phasesJson(r.totals);
            j["arm_motion"] = r.armMotion;
            j["arm_lower_bound"] = r.armLowerBound;
            j["bins"] = nlohmann::json::array();
            for (const Bin &b : r.bins)
                j["bins"].push_back({{"id", b.id}, {"category", b.category}});
            j["wall_time"] = r.wallTime;
            return j.dump(2) + "\n";
        }
    }  // namespace tools
}  // namespace ompl_grasp
