#include "ompl_grasp/ompl_plugins/GraspProblem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <ompl/util/Console.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        /* " name=value not in [lower, upper]" for each arm joint of \a q outside the model's limits ("" if none). */
        std::string outsideLimits(const RobotModel &model, const ArmVector &q)
        {
            std::ostringstream os;
            for (int i = 0; i < model.armDof(); ++i)
                if (q[i] < model.armLower()[i] || q[i] > model.armUpper()[i])
                    os << " " << model.armJointNames()[i] << "=" << q[i] << " not in [" << model.armLower()[i] << ", "
                       << model.armUpper()[i] << "]";
            return os.str();
        }
    }  // namespace

    GraspProblem::GraspProblem(const Config &config) : config_(config)
    {
        if (config_.robot.empty())
            throwError("GraspProblem: Config::robot (URDF path) is empty");
        if (config_.sceneData)
        {
            scene_ = *config_.sceneData;
            if (config_.scene.empty())
                config_.scene = scene_.source;
        }
        else if (config_.scene.empty())
            throwError("GraspProblem: Config::scene (scene YAML path) is empty");
        else
            scene_ = loadScene(config_.scene);
        std::string target = config_.target;
        if (target.empty())
        {
            if (!scene_.target)
                throwError(config_.scene, ": no target given (set Config::target or ompl_grasp.target in the scene)");
            target = *scene_.target;
        }
        config_.target = target;
        // throws "unknown object id" naming the known ones, then for a plane target (meshes are abstracted)
        if (!scene_.object(target).planes.empty())
            throwError(config_.scene, ": target '", target, "' is a plane: plane targets are not supported");

        // the scene may place this robot (by its URDF name) differently from its default (the WAM's) placement
        RobotModelOptions probe;
        probe.handFile = config_.handFile;
        probe.packagePath = config_.packagePath;
        const std::string robotName = RobotModel::fromUrdfFile(config_.robot, probe)->name();
        const auto placed = scene_.robots.find(robotName);
        const RobotPlacement *placement = placed != scene_.robots.end() ? &placed->second : nullptr;
        RobotModelOptions ro;
        if (config_.basePose)
            ro.X_WB = config_.basePose->toIsometry();
        else if (placement && placement->basePose)
            ro.X_WB = placement->basePose->toIsometry();
        else if (scene_.basePose)
            ro.X_WB = scene_.basePose->toIsometry();
        if (config_.handYaw)
            ro.handYaw = *config_.handYaw;
        else if (placement && placement->handYaw)
            ro.handYaw = *placement->handYaw;
        else if (scene_.handYaw)
            ro.handYaw = *scene_.handYaw;
        ro.handFile = config_.handFile;
        ro.packagePath = config_.packagePath;
        model_ = RobotModel::fromUrdfFile(config_.robot, ro);
        collision_ = std::make_shared<CollisionScene>(model_, scene_.objects);
        transfer_ = collision_;
        initial_ = collision_;
        velocity_ = config_.targetVelocity ? config_.targetVelocity : scene_.targetVelocity;
        if (config_.targetVelocity)
            validateTargetVelocity(*config_.targetVelocity, "GraspProblem: Config::targetVelocity");

        space_ = std::make_shared<ArmStateSpace>(model_);
        ss_ = std::make_shared<ompl::geometric::SimpleSetup>(space_);
        auto si = ss_->getSpaceInformation();
        if (!(config_.validityResolution > 0.0) || config_.validityResolution > 0.1)
            throwError("GraspProblem: validityResolution must be in (0, 0.1], got ", config_.validityResolution);
        si->setStateValidityCheckingResolution(config_.validityResolution);

        goal_ = std::make_shared<GraspGoalRegion>(si, collision_, target, config_.goal);
        // The arm travels with the hand open at spread 0; the goal region checks the turn to each grasp's
        // preshape at its pre-grasp state and the straight approach with that preshape.
        checker_ = std::make_shared<ArmValidityChecker>(si, collision_, goal_->graspChecker().hand().travelHand());
        // a target wider than the travel hand's aperture: the fingers open at the pre-grasp, so the grasp state is
        // valid with the opened hand (the straight fingers would be inside the object there)
        if (goal_->graspChecker().hand().opening() > 0.0)
        {
            goal_->setGraspStateChecker(
                std::make_shared<ArmValidityChecker>(si, collision_, goal_->graspChecker().hand().preshape(0.0)));
            OMPL_INFORM("GraspProblem: target '%s' is wider than the straight fingers' aperture: the preshapes open "
                        "them by %.3f rad at the pre-grasp, and its grasp states are valid with the opened hand only "
                        "(GraspRRT and BiGraspRRT plan it; stock OMPL planners need a goal state valid for the "
                        "planner's checker and do not)",
                        config_.target.c_str(), goal_->graspChecker().hand().opening());
        }
        ss_->setStateValidityChecker(checker_);
        ss_->setGoal(goal_);

        // start: Config > the scene's entry for this robot > (a robot the scene places: its ready configuration) >
        // the scene's start > the robot's ready configuration
        const std::vector<double> &ready = model_->hand().ready;
        const std::vector<double> *start = nullptr;
        std::string startSource;
        if (config_.start)
            start = &*config_.start, startSource = "GraspProblem: Config::start";
        else if (placement && placement->start)
            start = &*placement->start, startSource = config_.scene + ": ompl_grasp.robots." + model_->name() + ".start";
        else if (placement && !ready.empty())
            start = &ready;
        else if (scene_.start)
            start = &*scene_.start, startSource = config_.scene + ": ompl_grasp.start";
        else if (!ready.empty())
            start = &ready;
        if (start)
        {
            if (start->size() != static_cast<std::size_t>(model_->armDof()))
                throwError(startSource, ": expected ", model_->armDof(), " values, got ", start->size(), " (robot '",
                           model_->name(), "' has ", model_->armDof(), " arm joints",
                           config_.start ? std::string(")")
                                         : "; give a start for it, or place it under ompl_grasp.robots." + model_->name() +
                                               " in the scene)");
            ArmVector q = ArmVector::Zero();
            for (int i = 0; i < model_->armDof(); ++i)
                q[i] = (*start)[static_cast<std::size_t>(i)];
            // the scene's top-level start was written for another robot, most often
            if (!config_.start && !startSource.empty() && q.allFinite() && !model_->withinArmLimits(q))
                throwError(startSource, ": outside the joint limits of robot '", model_->name(), "':",
                           outsideLimits(*model_, q), " (give a start for it, or place it under ompl_grasp.robots.",
                           model_->name(), " in the scene: its start is then the hand description's ready "
                           "configuration)");
            setStartState(q);
        }
    }

    bool GraspProblem::hasStartState() const
    {
        return ss_->getProblemDefinition()->getStartStateCount() > 0;
    }

    ArmVector GraspProblem::startState() const
    {
        requireStartState();
        return ArmStateSpace::toArm(ss_->getProblemDefinition()->getStartState(0));
    }

    void GraspProblem::requireStartState() const
    {
        if (!hasStartState())
            throwError(config_.scene, ": no start configuration (set Config::start, ompl_grasp.start in the scene, "
                       "GraspProblem::setStartState or SimpleSetup::setStartState)");
    }

    void GraspProblem::setStartState(const ArmVector &q)
    {
        if (!q.allFinite())
            throwError("GraspProblem: start state must be finite");
        if (!model_->withinArmLimits(q))
        {
            throwError("GraspProblem: start state outside the joint limits:", outsideLimits(*model_, q));
        }
        CollisionReport report;
        if (!checker_->isValid(q, &report))
            throwError("GraspProblem: start state in collision: ", report.describe(*collision_));
        ompl::base::ScopedState<> s(space_);
        ArmStateSpace::copyFromArm(q, s.get());
        ss_->clearStartStates();
        ss_->addStartState(s);
        goal_->setIkPostureSeed(q);
    }

    GraspResult GraspProblem::graspResultFor(const ArmVector &graspState) const
    {
        GraspResult r;
        r.scorer = goal_->options().scorer;
        Grasp g;
        if (!goal_->graspForState(graspState, g))
        {
            r.reason = "the state is not a stored grasp";
            return r;
        }
        r.graspState = g.q;
        r.preGraspState = g.preGrasp;
        r.X_WG = g.X_WG;
        r.spread = g.spread;
        r.fingerOpening = goal_->graspChecker().hand().opening();
        r.preshape = g.preshape;
        r.handJoints = g.handClosed;
        r.contacts = g.contacts;
        r.quality = g.quality;
        r.forceClosure = g.forceClosure;
        r.formClosureMargin = g.formClosureMargin;
        r.internalForceMargin = g.internalForceMargin;
        GraspEvaluation ev;
        r.valid = goal_->graspChecker().evaluate(graspState, g.spread, ev);
        if (!r.valid)
            r.reason = "grasp does not re-validate: " + ev.reason;
        return r;
    }

    GraspResult GraspProblem::graspResult() const
    {
        if (!ss_->haveExactSolutionPath())
        {
            GraspResult r;
            r.scorer = goal_->options().scorer;
            r.reason = goal_->graspCount() ? "no exact solution path" : goal_->failureReason();
            if (r.reason.empty())
                r.reason = "no exact solution path";
            return r;
        }
        const auto &path = ss_->getProblemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
        return graspResultFor(ArmStateSpace::toArm(path->getStates().back()));
    }

    ompl::geometric::PathGeometric GraspProblem::executionPath(bool *approachVerified) const
    {
        auto si = ss_->getSpaceInformation();
        if (approachVerified)
            *approachVerified = false;
        if (!ss_->haveExactSolutionPath())
            return ompl::geometric::PathGeometric(si);
        const auto &path = *ss_->getProblemDefinition()->getSolutionPath()->as<ompl::geometric::PathGeometric>();
        const std::size_t n = path.getStateCount();
        Grasp g;
        if (n < 2 || !goal_->graspForState(ArmStateSpace::toArm(path.getState(n - 1)), g))
            return path;
        // Find the latest state from which the pre-grasp is directly reachable; the approach pre-grasp ->
        // grasp (with the preshape) was verified by the goal region.
        ompl::base::State *pre = si->allocState();
        ArmStateSpace::copyFromArm(g.preGrasp, pre);
        for (std::size_t i = n - 1; i-- > 0;)
        {
            const ArmVector qi = ArmStateSpace::toArm(path.getState(i));
            if ((qi - g.preGrasp).cwiseAbs().maxCoeff() < 1e-12 || si->checkMotion(path.getState(i), pre))
            {
                ompl::geometric::PathGeometric fixed(si);
                for (std::size_t k = 0; k <= i; ++k)
                    fixed.append(path.getState(k));
                if ((qi - g.preGrasp).cwiseAbs().maxCoeff() >= 1e-12)
                    fixed.append(pre);
                fixed.append(path.getState(n - 1));
                si->freeState(pre);
                if (approachVerified)
                    *approachVerified = true;
                return fixed;
            }
        }
        si->freeState(pre);
        return path;
    }

    PostGraspMotion GraspProblem::postGraspMotion(const GraspResult &grasp) const
    {
        PostGraspOptions o = config_.goal.postGrasp;
        o.liftHeight = config_.goal.liftCheckHeight > 0.0 ? config_.goal.liftCheckHeight : 0.1;
        o.minLiftHeight = std::min(o.minLiftHeight, o.liftHeight);
        return postGraspMotion(grasp, o);
    }

    PostGraspMotion GraspProblem::postGraspMotion(const GraspResult &grasp, const PostGraspOptions &options) const
    {
        PostGraspMotion motion;
        if (!grasp.valid)
        {
            motion.reason = "no valid grasp: " + grasp.reason;
            return motion;
        }
        options.validate();
        const auto scene = collision_->withObjectMode(config_.target, ObjectMode::Ignored);
        CollisionData cd(*scene);
        RobotData rd(*model_);
        const AttachedObject held = attachObject(*scene, cd, scene->objectIndex(config_.target),
                                                 static_cast<int>(model_->graspFrame()), grasp.graspState,
                                                 grasp.handJoints, options.attach);
        PostGraspContext context;
        context.scene = scene.get();
        context.held = &held;
        context.reach = &goal_->armReach();
        context.analytic = &goal_->analyticIk();
        ompl::RNG rng(1);  // unused: every IK step is seeded, without restarts
        planPostGrasp(context, cd, rd, rng, grasp.graspState, grasp.handJoints, options, motion);
        return motion;
    }

    void GraspProblem::setTargetTime(double time, const std::vector<std::pair<double, double>> &sweeps,
                                     double sweepMargin)
    {
        std::vector<SweptInterval> intervals;
        for (const auto &ab : sweeps)
            intervals.push_back({ab.first, ab.second, sweepMargin});
        setTargetTimeSwept(time, intervals);
    }

    void GraspProblem::setTargetTimeSwept(double time, const std::vector<SweptInterval> &sweeps)
    {
        if (!velocity_)
            throwError("GraspProblem::setTargetTime: the target ", config_.target, " has no velocity (static target)");
        if (!std::isfinite(time))
            throwError("GraspProblem::setTargetTime: need a finite time and a finite margin >= 0, got ", time);
        for (const SweptInterval &ab : sweeps)
        {
            if (!(ab.margin >= 0.0) || !std::isfinite(ab.margin))
                throwError("GraspProblem::setTargetTime: need a finite time and a finite margin >= 0, got ", time, ", ",
                           ab.margin);
            if (!std::isfinite(ab.from) || !std::isfinite(ab.to) || !(ab.from <= ab.to) || !(ab.to <= time))
                throwError("GraspProblem::setTargetTime: a swept interval [a, b] needs finite a <= b <= time (", time,
                           "), got [", ab.from, ", ", ab.to, "]");
        }
        if (!(config_.movingStandoffClearance >= 0.0) || !std::isfinite(config_.movingStandoffClearance))
            throwError("GraspProblem: Config::movingStandoffClearance must be finite and >= 0, got ",
                       config_.movingStandoffClearance);
        // everything is checked: from here on nothing throws before the problem is consistent again
        const Eigen::Vector3d v = *velocity_;
        collision_ = initial_->withObjectTranslated(config_.target, v * time);
        transfer_ = collision_;
        const int o = collision_->objectIndex(config_.target);
        for (std::size_t k = 0; k < sweeps.size(); ++k)
        {
            const double a = sweeps[k].from, b = sweeps[k].to, sweepMargin = sweeps[k].margin;
            if (!(b > a))
                continue;
            // the union of the target's world boxes at a and at b (a pure translation keeps every point of the object
            // inside that box in between), grown by the margin
            Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
            for (const ObjectGeometry &g : collision_->objectGeometries())
                if (g.object == o)
                    for (double t : {a, b})
                    {
                        lo = lo.cwiseMin(g.aabb.min_ + v * (t - time));
                        hi = hi.cwiseMax(g.aabb.max_ + v * (t - time));
                    }
            lo.array() -= sweepMargin;
            hi.array() += sweepMargin;
            SceneObject swept;
            swept.id = sweptVolumeId(k);
            ScenePrimitive box;
            const Eigen::Vector3d size = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-6));
            box.shape = ShapeSpec{ShapeType::Box, {size.x(), size.y(), size.z()}};
            box.X_WS = Eigen::Translation3d((lo + hi) / 2.0) * Eigen::Isometry3d::Identity();
            swept.primitives.push_back(box);
            transfer_ = transfer_->withAddedObject(swept, ObjectMode::Obstacle);
        }
        targetTime_ = time;

        auto si = ss_->getSpaceInformation();
        ss_->clear();
        GraspGoalOptions goal = config_.goal;
        if (goal.approach.standoff < 0.0)
            goal.approach.standoffClearance = std::max(goal.approach.standoffClearance, config_.movingStandoffClearance);
        goal_ = std::make_shared<GraspGoalRegion>(si, collision_, config_.target, goal);
        const Eigen::VectorXd travelHand = goal_->graspChecker().hand().travelHand();
        checker_ = std::make_shared<ArmValidityChecker>(si, transfer_, travelHand);
        goal_->setGraspStateChecker(
            std::make_shared<ArmValidityChecker>(si, collision_, goal_->graspChecker().hand().preshape(0.0)));
        ss_->setStateValidityChecker(checker_);
        ss_->setGoal(goal_);
        ss_->getProblemDefinition()->clearSolutionPaths();
    }

    void GraspProblem::clear()
    {
        ss_->clear();
        goal_->clear();
    }
}  // namespace ompl_grasp
