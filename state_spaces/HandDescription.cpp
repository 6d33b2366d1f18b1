#include "ompl_grasp/state_spaces/HandDescription.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    const char *handFamilyName(HandFamily family)
    {
        switch (family)
        {
            case HandFamily::Barrett:
                return "barrett";
            case HandFamily::ParallelJaw:
                return "parallel_jaw";
            case HandFamily::MultiFinger:
                return "multi_finger";
        }
        return "?";
    }

    HandDescription defaultBarrettHand()
    {
        HandDescription h;
        const char *prox[3] = {"bh_j12", "bh_j22", "bh_j32"};
        const char *dist[3] = {"bh_j13", "bh_j23", "bh_j33"};
        for (int k = 0; k < 3; ++k)
        {
            FingerDescription f;
            f.name = "F" + std::to_string(k + 1);
            f.joints = {prox[k], dist[k]};
            f.coupling = {1.0, 1.0 / 3.0};
            h.fingers.push_back(f);
        }
        h.preshapeJoints = {"bh_j11"};
        h.preshapeValues = {0.0, 1.0471975511965976, 1.5707963267948966};
        h.maxOpening = -1.0;  // from the URDF
        return h;
    }

    namespace
    {
        struct Reader
        {
            const std::string &source;

            [[noreturn]] void fail(const std::string &field, const std::string &what) const
            {
                throwError(source, ": field '", field, "': ", what);
            }
            double number(const YAML::Node &n, const std::string &field) const
            {
                double v = 0.0;
                try
                {
                    v = n.as<double>();
                }
                catch (const YAML::Exception &)
                {
                    fail(field, "expected a number");
                }
                if (!std::isfinite(v))
                    fail(field, "must be finite");
                return v;
            }
            std::string text(const YAML::Node &n, const std::string &field) const
            {
                if (!n.IsScalar())
                    fail(field, "expected a name");
                return n.as<std::string>();
            }
            std::vector<std::string> names(const YAML::Node &n, const std::string &field) const
            {
                if (!n.IsSequence())
                    fail(field, "expected a list of names");
                std::vector<std::string> out;
                for (std::size_t i = 0; i < n.size(); ++i)
                    out.push_back(text(n[i], field + "[" + std::to_string(i) + "]"));
                return out;
            }
            std::vector<double> numbers(const YAML::Node &n, const std::string &field) const
            {
                if (!n.IsSequence())
                    fail(field, "expected a list of numbers");
                std::vector<double> out;
                for (std::size_t i = 0; i < n.size(); ++i)
                    out.push_back(number(n[i], field + "[" + std::to_string(i) + "]"));
                return out;
            }
        };
    }  // namespace

    HandDescription parseHandDescription(const std::string &yaml, const std::string &sourceName)
    {
        YAML::Node root;
        try
        {
            root = YAML::Load(yaml);
        }
        catch (const YAML::Exception &e)
        {
            throwError(sourceName, ": malformed YAML: ", e.what());
        }
        if (!root.IsMap())
            throwError(sourceName, ": a hand description must be a YAML map (docs/ROBOT.md)");
        const Reader r{sourceName};
        static const std::set<std::string> known = {"family",       "palm_link",   "mount_joint", "fingers",
                                                    "preshape",     "breakaway",   "close_speed", "finger_force", "max_opening",
                                                    "mu",           "contact_links", "ready",       "acceleration",  "min_contacts", "preferred_contacts", "scorer",        "grasp_frame"};
        for (const auto &kv : root)
        {
            const std::string key = kv.first.as<std::string>();
            if (!known.count(key))
                r.fail(key, "unknown field (known: family, palm_link, mount_joint, fingers, preshape, breakaway, "
                            "close_speed, finger_force, max_opening, mu, contact_links, ready, acceleration, min_contacts, preferred_contacts, scorer, grasp_frame)");
        }
        HandDescription h;
        h.source = sourceName;
        h.preshapeJoints.clear();
        h.preshapeValues.clear();
        if (!root["family"])
            r.fail("family", "missing (barrett, parallel_jaw or multi_finger)");
        const std::string family = r.text(root["family"], "family");
        if (family == "barrett")
            h.family = HandFamily::Barrett;
        else if (family == "parallel_jaw")
            h.family = HandFamily::ParallelJaw;
        else if (family == "multi_finger")
            h.family = HandFamily::MultiFinger;
        else
            r.fail("family", "unknown family '" + family + "' (barrett, parallel_jaw or multi_finger)");
        if (!root["palm_link"])
            r.fail("palm_link", "missing (the URDF link the fingers are mounted on)");
        h.palmLink = r.text(root["palm_link"], "palm_link");
        if (root["grasp_frame"])
            h.graspFrame = r.text(root["grasp_frame"], "grasp_frame");
        h.mountJoint = root["mount_joint"] ? r.text(root["mount_joint"], "mount_joint") : "";
        if (!root["fingers"] || !root["fingers"].IsSequence() || root["fingers"].size() == 0)
            r.fail("fingers", "missing or empty (a list of {name, joints, coupling, close_direction})");
        const YAML::Node fingers = root["fingers"];
        for (std::size_t i = 0; i < fingers.size(); ++i)
        {
            const std::string field = "fingers[" + std::to_string(i) + "]";
            const YAML::Node fn = fingers[i];
            if (!fn.IsMap())
                r.fail(field, "expected a map {name, joints, coupling, close_direction}");
            FingerDescription f;
            f.name = fn["name"] ? r.text(fn["name"], field + ".name") : "F" + std::to_string(i + 1);
            if (!fn["joints"])
                r.fail(field + ".joints", "missing (the finger's movable joints, palm first)");
            f.joints = r.names(fn["joints"], field + ".joints");
            if (f.joints.empty())
                r.fail(field + ".joints", "must name at least one joint");
            if (fn["coupling"])
            {
                f.coupling = r.numbers(fn["coupling"], field + ".coupling");
                if (f.coupling.size() != f.joints.size())
                    r.fail(field + ".coupling", "needs one ratio per joint (" + std::to_string(f.joints.size()) + ")");
                for (double c : f.coupling)
                    if (!(c > 0.0))
                        r.fail(field + ".coupling", "ratios must be > 0");
            }
            else
                f.coupling.assign(f.joints.size(), 1.0);
            if (fn["close_direction"])
            {
                const double d = r.number(fn["close_direction"], field + ".close_direction");
                if (d != 1.0 && d != -1.0)
                    r.fail(field + ".close_direction", "must be 1 (toward the upper limits) or -1 (toward the lower)");
                f.closeDirection = static_cast<int>(d);
            }
            h.fingers.push_back(f);
        }
        if (const YAML::Node p = root["preshape"])
        {
            if (!p.IsMap())
                r.fail("preshape", "expected a map {joints, values}");
            if (p["joints"])
                h.preshapeJoints = r.names(p["joints"], "preshape.joints");
            if (p["values"])
                h.preshapeValues = r.numbers(p["values"], "preshape.values");
            if (!h.preshapeJoints.empty() && h.preshapeValues.empty())
                r.fail("preshape.values", "missing (the preshape values the approach rules may use)");
        }
        h.breakaway = h.family == HandFamily::Barrett;
        if (root["breakaway"])
        {
            try
            {
                h.breakaway = root["breakaway"].as<bool>();
            }
            catch (const YAML::Exception &)
            {
                r.fail("breakaway", "expected true or false");
            }
        }
        if (root["close_speed"])
        {
            h.closeSpeed = r.number(root["close_speed"], "close_speed");
            if (!(h.closeSpeed > 0.0))
                r.fail("close_speed", "must be > 0");
        }
        if (root["max_opening"])
        {
            h.maxOpening = r.number(root["max_opening"], "max_opening");
            if (!(h.maxOpening >= 0.0) || !std::isfinite(h.maxOpening))
                r.fail("max_opening", "must be a finite angle >= 0 (rad)");
        }
        if (const YAML::Node ff = root["finger_force"])
        {
            if (!ff.IsMap() || !ff["min"] || !ff["max"])
                r.fail("finger_force", "expected {min: N, max: N}");
            h.minFingerForce = r.number(ff["min"], "finger_force.min");
            h.maxFingerForce = r.number(ff["max"], "finger_force.max");
            if (!(h.minFingerForce > 0.0) || !(h.maxFingerForce >= h.minFingerForce))
                r.fail("finger_force", "needs 0 < min <= max");
        }
        if (root["mu"])
        {
            h.mu = r.number(root["mu"], "mu");
            if (!(h.mu > 0.0) || h.mu > 5.0)
                r.fail("mu", "must be in (0, 5]");
        }
        if (root["contact_links"])
            h.contactLinks = r.names(root["contact_links"], "contact_links");
        if (root["ready"])
            h.ready = r.numbers(root["ready"], "ready");
        for (const char *key : {"min_contacts", "preferred_contacts"})
            if (root[key])
            {
                const double v = r.number(root[key], key);
                if (!(v >= 1.0) || v != std::floor(v) || v > 20.0)
                    r.fail(key, "must be an integer in [1, 20]");
                (std::string(key) == "min_contacts" ? h.minContacts : h.preferredContacts) = static_cast<int>(v);
            }
        if (root["scorer"])
        {
            h.scorer = r.text(root["scorer"], "scorer");
            if (h.scorer != "epsilon" && h.scorer != "lp" && h.scorer != "harada")
                r.fail("scorer", "unknown scorer '" + h.scorer + "' (epsilon, lp or harada)");
        }
        if (h.family == HandFamily::MultiFinger && h.fingers.size() < 2)
            r.fail("fingers", "a multi_finger hand has at least 2 fingers, got " + std::to_string(h.fingers.size()));
        if (h.family == HandFamily::ParallelJaw || (h.family == HandFamily::MultiFinger && h.fingers.size() == 2))
        {
            if (!root["scorer"])
                h.scorer = "lp";
            if (!root["min_contacts"])
                h.minContacts = 2;
            if (!root["preferred_contacts"])
                h.preferredContacts = 2;
        }
        if (root["acceleration"])
        {
            h.acceleration = r.numbers(root["acceleration"], "acceleration");
            for (double a : h.acceleration)
                if (!(a > 0.0))
                    r.fail("acceleration", "limits must be > 0 (rad/s^2)");
        }
        if (h.family == HandFamily::Barrett)
        {
            if (h.fingers.size() != 3)
                r.fail("fingers", "a barrett hand has 3 fingers (F1, F2 on the spread, F3 fixed), got " +
                                      std::to_string(h.fingers.size()));
            for (std::size_t i = 0; i < h.fingers.size(); ++i)
                if (h.fingers[i].joints.size() != 2)
                    r.fail("fingers[" + std::to_string(i) + "].joints", "a barrett finger has 2 joints (proximal, distal)");
            if (h.preshapeJoints.size() != 1)
                r.fail("preshape.joints", "a barrett hand has one spread joint (its mirror mimics it in the URDF)");
        }
        else if (h.family == HandFamily::MultiFinger)
        {
            if (h.preshapeJoints.empty())
                h.preshapeValues = {0.0};
        }
        else
        {
            if (h.fingers.size() != 2)
                r.fail("fingers", "a parallel_jaw hand has 2 fingers, got " + std::to_string(h.fingers.size()));
            for (std::size_t i = 0; i < h.fingers.size(); ++i)
                if (h.fingers[i].joints.size() != 1)
                    r.fail("fingers[" + std::to_string(i) + "].joints",
                           "a parallel_jaw finger has 1 movable joint (the others follow by <mimic> or are fixed)");
            if (!h.preshapeJoints.empty())
                r.fail("preshape.joints", "a parallel_jaw hand has no preshape joints");
            h.preshapeValues = {0.0};
        }
        return h;
    }

    HandDescription loadHandDescription(const std::string &path)
    {
        std::ifstream in(path);
        if (!in)
            throwError(path, ": cannot open hand description file");
        std::stringstream ss;
        ss << in.rdbuf();
        return parseHandDescription(ss.str(), path);
    }
}  // namespace ompl_grasp
