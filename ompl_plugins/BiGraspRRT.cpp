#include "ompl_grasp/ompl_plugins/BiGraspRRT.h"

#include <chrono>
#include <cmath>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>
#include <limits>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/detail/Timing.h"
#include "ompl_grasp/state_spaces/ArmStateSpace.h"

namespace ompl_grasp
{
    BiGraspRRT::BiGraspRRT(const ompl::base::SpaceInformationPtr &si) : BiGraspRRT(si, "BiGraspRRT")
    {
    }

    BiGraspRRT::BiGraspRRT(const ompl::base::SpaceInformationPtr &si, const std::string &name)
      : ompl::base::Planner(si, name)
    {
        specs_.recognizedGoal = ompl::base::GOAL_SAMPLEABLE_REGION;
        specs_.directed = true;
        declareParam<double>("range", this, &BiGraspRRT::setRange, &BiGraspRRT::getRange, "0.:1.:10000.");
        declareParam<double>("new_goal_probability", this, &BiGraspRRT::setNewGoalProbability,
                             &BiGraspRRT::getNewGoalProbability, "0.:.05:1.");
        declareParam<double>("grasp_probability", this, &BiGraspRRT::setGraspProbability,
                             &BiGraspRRT::getGraspProbability, "0.:.05:1.");
        declareParam<double>("approach_step_translation", this, &BiGraspRRT::setApproachStepTranslation,
                             &BiGraspRRT::getApproachStepTranslation, "0.001:0.001:0.1");
        declareParam<double>("approach_step_rotation", this, &BiGraspRRT::setApproachStepRotation,
                             &BiGraspRRT::getApproachStepRotation, "0.5:0.5:45.");
        declareParam<int>("max_approach_steps", this, &BiGraspRRT::setMaxApproachSteps, &BiGraspRRT::getMaxApproachSteps,
                          "1:1:10000");
        declareParam<double>("min_quality", this, &BiGraspRRT::setMinQuality, &BiGraspRRT::getMinQuality, "0.:0.001:1.");
        declareParam<int>("min_contacts", this, &BiGraspRRT::setMinContacts, &BiGraspRRT::getMinContacts, "1:1:10");
        declareParam<std::string>("scorer", this, &BiGraspRRT::setScorer, &BiGraspRRT::getScorer, "epsilon,lp,harada");
        addPlannerProgressProperty("time_rrt REAL", [this] { return std::to_string(pTimeRrt_.load()); });
        addPlannerProgressProperty("time_approach REAL", [this] { return std::to_string(pTimeApproach_.load()); });
        addPlannerProgressProperty("time_scoring REAL", [this] { return std::to_string(pTimeScoring_.load()); });
        addPlannerProgressProperty("time_ik REAL", [this] { return std::to_string(pTimeIk_.load()); });
        addPlannerProgressProperty("grasp_attempts INTEGER", [this] { return std::to_string(pAttempts_.load()); });
        addPlannerProgressProperty("goal_roots INTEGER", [this] { return std::to_string(pRoots_.load()); });
        addPlannerProgressProperty("grasp_quality REAL", [this] { return std::to_string(pQuality_.load()); });
    }

    BiGraspRRT::~BiGraspRRT()
    {
        freeMemory();
    }

    void BiGraspRRT::setNewGoalProbability(double p)
    {
        if (!(p >= 0.0 && p <= 1.0))
            throwError(getName(), ": new_goal_probability must be in [0, 1], got ", p);
        newGoalProbability_ = p;
    }

    void BiGraspRRT::setGraspProbability(double p)
    {
        if (!(p >= 0.0 && p <= 1.0))
            throwError(getName(), ": grasp_probability must be in [0, 1], got ", p);
        graspProbability_ = p;
    }

    void BiGraspRRT::setScorer(const std::string &name)
    {
        createGraspScorer(name);  // validates
        scorer_ = name;
        acceptanceSet_ = true;
    }

    void BiGraspRRT::syncAcceptance(GraspGoalRegion &region)
    {
        if (acceptanceSet_)
        {
            region.setAcceptance(scorer_, minQuality_, minContacts_);
            return;
        }
        scorer_ = region.options().scorer;
        minQuality_ = region.options().grasp.minScore;
        minContacts_ = region.options().grasp.minContacts;
    }

    void BiGraspRRT::setup()
    {
        ompl::base::Planner::setup();
        // Default range: kDefaultRangeFraction of the space's extent (~1 rad for the WAM) instead of SelfConfig's
        // 0.2 (~2.6 rad): in clutter a long extension usually ends in a collision and is then discarded whole;
        // measured on the box / bookshelf / table scenes it halves the tree time without changing table.
        if (maxDistance_ < std::numeric_limits<double>::epsilon())
            maxDistance_ = kDefaultRangeFraction * si_->getMaximumExtent();
        if (!tStart_)
            tStart_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion *>(this));
        if (!tGoal_)
            tGoal_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion *>(this));
        tStart_->setDistanceFunction([this](const Motion *a, const Motion *b) { return distance(a, b); });
        tGoal_->setDistanceFunction([this](const Motion *a, const Motion *b) { return distance(a, b); });
        auto armSpace = std::dynamic_pointer_cast<ArmStateSpace>(si_->getStateSpace());
        if (armSpace)
            robotData_ = std::make_unique<RobotData>(*armSpace->robotModel());
    }

    void BiGraspRRT::freeMemory()
    {
        if (scratch_)
        {
            si_->freeState(scratch_);
            scratch_ = nullptr;
        }
        for (Motion *m : motions_)
        {
            if (m->state)
                si_->freeState(m->state);
            delete m;
        }
        motions_.clear();
    }

    void BiGraspRRT::clear()
    {
        ompl::base::Planner::clear();
        sampler_.reset();
        freeMemory();
        if (tStart_)
            tStart_->clear();
        if (tGoal_)
            tGoal_->clear();
        grasps_.clear();
        timing_ = GraspPlannerTiming();
        publishTiming();
        connectionPoint_ = {nullptr, nullptr};
    }

    BiGraspRRT::GrowState BiGraspRRT::growTree(TreeData &tree, Motion *target, Motion *&added)
    {
        Motion *nmotion = tree->nearest(target);
        const ompl::base::State *dstate = target->state;
        bool reach = true;
        const double d = si_->distance(nmotion->state, target->state);
        if (d > maxDistance_)
        {
            if (!scratch_)
                scratch_ = si_->allocState();
            si_->getStateSpace()->interpolate(nmotion->state, target->state, maxDistance_ / d, scratch_);
            dstate = scratch_;
            reach = false;
        }
        const bool valid = nmotion->startTree ? si_->checkMotion(nmotion->state, dstate)
                                              : si_->checkMotion(dstate, nmotion->state);
        if (!valid)
            return TRAPPED;
        auto *m = new Motion();
        m->state = si_->allocState();
        si_->copyState(m->state, dstate);
        m->parent = nmotion;
        m->root = nmotion->root;
        m->startTree = nmotion->startTree;
        motions_.push_back(m);
        tree->add(m);
        added = m;
        return reach ? REACHED : ADVANCED;
    }

    BiGraspRRT::Motion *BiGraspRRT::addGoalRoot(const ompl::base::PlannerTerminationCondition &ptc,
                                                GraspGoalRegion *region)
    {
        if (region)
        {
            Grasp g;
            GraspGoalStatistics local;
            const bool ok = region->findGrasp(g, [&ptc] { return ptc.eval(); }, &local);
            timing_.ik += local.timeIk;
            timing_.scoring += local.timeScoring;
            timing_.approach += local.timeTotal - local.timeIk - local.timeScoring;
            timing_.graspAttempts += local.attempts;
            if (!ok)
                return nullptr;
            auto *m = new Motion();
            m->state = si_->allocState();
            ArmStateSpace::copyFromArm(g.preGrasp, m->state);
            m->root = m->state;
            m->startTree = false;
            m->grasp = static_cast<int>(grasps_.size());
            grasps_.push_back(g);
            motions_.push_back(m);
            tGoal_->add(m);
            ++timing_.goalRoots;
            return m;
        }
        const ompl::base::State *st = tGoal_->size() == 0 ? pis_.nextGoal(ptc) : pis_.nextGoal();
        if (!st)
            return nullptr;
        auto *m = new Motion();
        m->state = si_->allocState();
        si_->copyState(m->state, st);
        m->root = m->state;
        m->startTree = false;
        motions_.push_back(m);
        tGoal_->add(m);
        ++timing_.goalRoots;
        return m;
    }

    bool BiGraspRRT::tryApproach(const ompl::base::PlannerTerminationCondition &ptc, GraspGoalRegion &region,
                                 Motion *&last, Grasp &grasp)
    {
        if (!robotData_ || motions_.empty())
            return false;
        const RobotModel &model = *region.collisionScene()->robot();
        // a random start-tree node (motions_ holds both trees; start-tree nodes are never rare: the start tree
        // always has at least its root, and rejection stops after a few draws)
        Motion *node = nullptr;
        for (int k = 0; k < 16 && !node; ++k)
        {
            Motion *m = motions_[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(motions_.size()) - 1))];
            if (m->startTree)
                node = m;
        }
        if (!node)
            node = motions_.front()->startTree ? motions_.front() : nullptr;
        if (!node)
            return false;
        const auto t0 = std::chrono::steady_clock::now();
        const ArmVector q0 = ArmStateSpace::toArm(node->state);
        armForwardKinematics(model, *robotData_, q0);
        double spread = 0.0;
        const Eigen::Isometry3d X_target =
            detail::approachTarget(region, robotData_->X_WL[model.graspFrame()], spread);
        ompl::base::State *a = si_->allocState(), *b = si_->allocState();
        detail::ApproachOutcome out;
        detail::runApproach(si_, model, *robotData_, q0, X_target, approach_, ptc, a, b, out);
        si_->freeState(a);
        si_->freeState(b);
        Motion *parent = node;
        for (const ArmVector &q : out.states)
        {
            auto *m = new Motion();
            m->state = si_->allocState();
            ArmStateSpace::copyFromArm(q, m->state);
            m->parent = parent;
            m->root = parent->root;
            m->startTree = true;
            motions_.push_back(m);
            tStart_->add(m);
            parent = m;
        }
        timing_.approach += detail::secondsSince(t0);
        if (out.states.empty() || out.interrupted)
            return false;
        const ArmVector qg = out.states.back();
        ++timing_.graspAttempts;
        const auto t1 = std::chrono::steady_clock::now();
        GraspEvaluation ev;
        const bool accepted = region.graspChecker().evaluate(qg, spread, ev);
        timing_.scoring += detail::secondsSince(t1);
        if (!accepted || ev.score < minQuality_ || static_cast<int>(ev.contacts.size()) < minContacts_)
            return false;
        // pre-grasp: the approach state about the stand-off distance before the grasp
        armForwardKinematics(model, *robotData_, qg);
        grasp.X_WG = robotData_->X_WL[model.graspFrame()];
        grasp.preGrasp = q0;
        for (std::size_t i = out.states.size(); i-- > 0;)
        {
            armForwardKinematics(model, *robotData_, out.states[i]);
            if ((robotData_->X_WL[model.graspFrame()].translation() - grasp.X_WG.translation()).norm() >=
                region.options().approach.standoff)
            {
                grasp.preGrasp = out.states[i];
                break;
            }
        }
        grasp.q = qg;
        grasp.spread = spread;
        grasp.preshape = region.graspChecker().hand().preshape(spread);
        grasp.handClosed = ev.qHand;
        grasp.contacts = ev.contacts;
        grasp.quality = ev.score;
        grasp.forceClosure = ev.forceClosure;
        grasp.formClosureMargin = ev.formClosureMargin;
        grasp.internalForceMargin = ev.internalForceMargin;
        grasp.rule = -1;
        region.addGrasp(grasp);
        last = parent;
        return true;
    }

    void BiGraspRRT::buildSolution(Motion *startSide, Motion *goalSide, GraspGoalRegion *region)
    {
        // startSide and goalSide hold the same state: the path runs start -> startSide, then on from goalSide's
        // parent to its goal root (and on to the grasp state for a grasp root)
        std::vector<Motion *> mpath1;
        for (Motion *m = startSide; m; m = m->parent)
            mpath1.push_back(m);
        Motion *root = goalSide;
        std::size_t goalCount = 0;
        for (Motion *m = goalSide->parent; m; m = m->parent, ++goalCount)
            root = m;
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        path->getStates().reserve(mpath1.size() + goalCount + 1);
        for (auto it = mpath1.rbegin(); it != mpath1.rend(); ++it)
            path->append((*it)->state);
        for (Motion *m = goalSide->parent; m; m = m->parent)
            path->append(m->state);
        if (region && root->grasp >= 0)
        {
            const Grasp &g = grasps_[root->grasp];
            ompl::base::State *s = si_->allocState();
            ArmStateSpace::copyFromArm(g.q, s);
            path->append(s);
            si_->freeState(s);
            timing_.graspQuality = g.quality;
        }
        pdef_->addSolutionPath(path, false, 0.0, getName());
    }

    void BiGraspRRT::addApproachSolution(Motion *last, const Grasp &grasp)
    {
        std::size_t n = 0;
        for (Motion *m = last; m; m = m->parent)
            ++n;
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        std::vector<ompl::base::State *> &states = path->getStates();
        states.resize(n, nullptr);
        for (Motion *m = last; m; m = m->parent)
            states[--n] = si_->cloneState(m->state);
        timing_.graspQuality = grasp.quality;
        pdef_->addSolutionPath(path, false, 0.0, getName());
    }

    bool BiGraspRRT::connectStartTreeTo(const ompl::base::PlannerTerminationCondition &ptc, Motion *goalMotion,
                                        GraspGoalRegion *region)
    {
        Motion *reached = nullptr;
        GrowState gs = ADVANCED;
        while (gs == ADVANCED && !ptc)
            gs = growTree(tStart_, goalMotion, reached);
        if (gs != REACHED)
            return false;
        connectionPoint_ = {reached->state, goalMotion->state};
        buildSolution(reached, goalMotion, region);
        return true;
    }

    ompl::base::PlannerStatus BiGraspRRT::solve(const ompl::base::PlannerTerminationCondition &ptc)
    {
        checkValidity();
        const auto tStart = std::chrono::steady_clock::now();
        auto *goal = dynamic_cast<ompl::base::GoalSampleableRegion *>(pdef_->getGoal().get());
        if (!goal)
        {
            OMPL_ERROR("%s: Unknown type of goal (needs a GoalSampleableRegion)", getName().c_str());
            return ompl::base::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
        }
        auto *region = dynamic_cast<GraspGoalRegion *>(goal);
        if (region)
            syncAcceptance(*region);
        const GraspPlannerTiming before = timing_;

        addStartStates();
        if (tStart_->size() == 0)
        {
            OMPL_ERROR("%s: Motion planning start tree could not be initialized!", getName().c_str());
            return ompl::base::PlannerStatus::INVALID_START;
        }
        if (!goal->couldSample())
        {
            OMPL_ERROR("%s: Insufficient states in sampleable goal region", getName().c_str());
            return ompl::base::PlannerStatus::INVALID_GOAL;
        }
        if (!sampler_)
            sampler_ = si_->allocStateSampler();

        auto *rmotion = new Motion();
        rmotion->state = si_->allocState();
        bool startTree = true;
        bool solved = false;
        while (!ptc)
        {
            if (tGoal_->size() == 0 || rng_.uniform01() < newGoalProbability_)
            {
                Motion *root = addGoalRoot(ptc, region);
                if (tGoal_->size() == 0)
                {
                    if (!goal->couldSample() || (!region && !pis_.haveMoreGoalStates()))
                        break;
                    continue;
                }
                // a new root is first offered to the start tree directly (RRT-Connect's connect step toward it):
                // in open scenes the grasp is often reachable in a few straight extensions
                if (root && connectStartTreeTo(ptc, root, region))
                {
                    solved = true;
                    break;
                }
            }
            if (region && graspProbability_ > 0.0 && rng_.uniform01() < graspProbability_)
            {
                Motion *last = nullptr;
                Grasp g;
                if (tryApproach(ptc, *region, last, g))
                {
                    addApproachSolution(last, g);
                    solved = true;
                    break;
                }
            }
            TreeData &tree = startTree ? tStart_ : tGoal_;
            TreeData &other = startTree ? tGoal_ : tStart_;
            startTree = !startTree;
            sampler_->sampleUniform(rmotion->state);
            Motion *added = nullptr;
            if (growTree(tree, rmotion, added) == TRAPPED)
                continue;
            // connect the other tree to the new state
            Motion target;
            target.state = added->state;
            GrowState gs = ADVANCED;
            Motion *reached = nullptr;
            while (gs == ADVANCED && !ptc)
                gs = growTree(other, &target, reached);
            if (gs == REACHED)
            {
                Motion *startSide = added->startTree ? added : reached;
                Motion *goalSide = added->startTree ? reached : added;
                connectionPoint_ = {startSide->state, goalSide->state};
                buildSolution(startSide, goalSide, region);
                solved = true;
                break;
            }
        }
        si_->freeState(rmotion->state);
        delete rmotion;
        finishTiming(tStart, before.total);
        OMPL_INFORM("%s: %u start + %u goal states, %ld goal roots, %s", getName().c_str(), tStart_->size(),
                    tGoal_->size(), timing_.goalRoots, solved ? "solved" : "no solution");
        if (solved)
            return ompl::base::PlannerStatus::EXACT_SOLUTION;
        if (region && !region->couldSample() && region->graspCount() == 0)
        {
            OMPL_ERROR("%s: %s", getName().c_str(), region->failureReason().c_str());
            return ompl::base::PlannerStatus::INVALID_GOAL;
        }
        return ompl::base::PlannerStatus::TIMEOUT;
    }

    void BiGraspRRT::addStartStates()
    {
        while (const ompl::base::State *st = pis_.nextStart())
        {
            auto *m = new Motion();
            m->state = si_->allocState();
            si_->copyState(m->state, st);
            m->root = m->state;
            m->startTree = true;
            motions_.push_back(m);
            tStart_->add(m);
        }
    }

    void BiGraspRRT::finishTiming(std::chrono::steady_clock::time_point tStart, double totalBefore)
    {
        timing_.total = totalBefore + detail::secondsSince(tStart);
        timing_.rrt = timing_.total - timing_.approach - timing_.scoring - timing_.ik;
        publishTiming();
    }

    void BiGraspRRT::publishTiming()
    {
        pTimeRrt_ = timing_.rrt;
        pTimeApproach_ = timing_.approach;
        pTimeScoring_ = timing_.scoring;
        pTimeIk_ = timing_.ik;
        pAttempts_ = timing_.graspAttempts;
        pRoots_ = timing_.goalRoots;
        pQuality_ = timing_.graspQuality;
    }

    GraspPlannerTiming BiGraspRRT::timing() const
    {
        return timing_;
    }

    void BiGraspRRT::getPlannerData(ompl::base::PlannerData &data) const
    {
        ompl::base::Planner::getPlannerData(data);
        for (const Motion *m : motions_)
        {
            if (m->startTree)
            {
                if (!m->parent)
                    data.addStartVertex(ompl::base::PlannerDataVertex(m->state, 1));
                else
                    data.addEdge(ompl::base::PlannerDataVertex(m->parent->state, 1),
                                 ompl::base::PlannerDataVertex(m->state, 1));
            }
            else
            {
                if (!m->parent)
                    data.addGoalVertex(ompl::base::PlannerDataVertex(m->state, 2));
                else
                    data.addEdge(ompl::base::PlannerDataVertex(m->state, 2),
                                 ompl::base::PlannerDataVertex(m->parent->state, 2));
            }
        }
        if (connectionPoint_.first && connectionPoint_.second)
            data.addEdge(ompl::base::PlannerDataVertex(connectionPoint_.first, 1),
                         ompl::base::PlannerDataVertex(connectionPoint_.second, 2));
        data.properties["time_rrt REAL"] = std::to_string(timing_.rrt);
        data.properties["time_approach REAL"] = std::to_string(timing_.approach);
        data.properties["time_scoring REAL"] = std::to_string(timing_.scoring);
        data.properties["time_ik REAL"] = std::to_string(timing_.ik);
        data.properties["grasp_attempts INTEGER"] = std::to_string(timing_.graspAttempts);
        data.properties["goal_roots INTEGER"] = std::to_string(timing_.goalRoots);
        data.properties["grasp_quality REAL"] = std::to_string(timing_.graspQuality);
    }
}  // namespace ompl_grasp
