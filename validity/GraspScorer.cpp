#include "ompl_grasp/validity/GraspScorer.h"

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        GraspQualityWorkspace &workspace()
        {
            thread_local GraspQualityWorkspace ws;
            return ws;
        }
    }  // namespace

    double EpsilonScorer::score(const GraspContacts &grasp) const
    {
        if (grasp.contacts.size() < 2)
            return 0.0;
        return epsilonQuality(grasp.contacts, grasp.center, grasp.torqueScale, coneEdges_, workspace());
    }

    double ForceClosureScorer::score(const GraspContacts &grasp) const
    {
        if (grasp.contacts.size() < 2)
            return 0.0;
        ForceClosureOptions o = options_;
        o.center = grasp.center;
        o.torqueScale = grasp.torqueScale;
        o.handJacobian = grasp.handJacobian;
        const ForceClosureResult r = checkForceClosure(grasp.contacts, o, workspace());
        return r.forceClosure ? r.formClosureMargin : 0.0;
    }

    double HaradaScorer::score(const GraspContacts &grasp) const
    {
        if (grasp.contacts.size() < 3)
            return 0.0;
        return haradaQuality(grasp.contacts, grasp.center, grasp.torqueScale, workspace());
    }

    GraspScorerPtr createGraspScorer(const std::string &name)
    {
        if (name == "epsilon")
            return std::make_shared<EpsilonScorer>();
        if (name == "lp")
            return std::make_shared<ForceClosureScorer>();
        if (name == "harada")
            return std::make_shared<HaradaScorer>();
        throwError("unknown grasp scorer '", name, "' (choose epsilon, lp or harada)");
    }
}  // namespace ompl_grasp
