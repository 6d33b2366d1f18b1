#include "ompl_grasp/state_spaces/RobotModel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include <urdf_parser/urdf_parser.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        Eigen::Isometry3d toIsometry(const urdf::Pose &pose)
        {
            Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
            X.translation() << pose.position.x, pose.position.y, pose.position.z;
            double qx, qy, qz, qw;
            pose.rotation.getQuaternion(qx, qy, qz, qw);
            X.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
            return X;
        }

        /** Resolves a URDF mesh filename: package://NAME/REST through \a packagePath and OMPL_GRASP_PACKAGE_PATH,
            file:// and absolute paths as they are, relative ones against \a baseDir. Throws Error naming the link
            when no file is found. */
        std::string resolveMeshFile(const std::string &name, const std::string &baseDir,
                                    const std::vector<std::string> &packagePath, const std::string &context)
        {
            namespace fs = std::filesystem;
            std::string n = name;
            if (n.rfind("file://", 0) == 0)
                n = n.substr(7);
            if (n.rfind("package://", 0) == 0)
            {
                const std::string rest = n.substr(10);
                const std::size_t slash = rest.find('/');
                if (slash == std::string::npos || slash == 0)
                    throwError(context, ": mesh '", name, "': expected package://NAME/PATH");
                const std::string pkg = rest.substr(0, slash), path = rest.substr(slash + 1);
                std::vector<std::string> dirs = packagePath;
                if (const char *env = std::getenv("OMPL_GRASP_PACKAGE_PATH"))
                {
                    std::stringstream ss(env);
                    std::string d;
                    while (std::getline(ss, d, ':'))
                        if (!d.empty())
                            dirs.push_back(d);
                }
                for (const std::string &d : dirs)
                {
                    const fs::path p = fs::path(d) / pkg / path;
                    if (fs::is_regular_file(p))
                        return p.string();
                    if (fs::path(d).filename() == pkg && fs::is_regular_file(fs::path(d) / path))
                        return (fs::path(d) / path).string();
                }
                std::string searched;
                for (const std::string &d : dirs)
                    searched += (searched.empty() ? "" : ", ") + d;
                throwError(context, ": mesh '", name, "': package '", pkg, "' not found (searched: ",
                           searched.empty() ? std::string("nothing") : searched,
                           "; set OMPL_GRASP_PACKAGE_PATH, RobotModelOptions::packagePath or --package-path)");
            }
            fs::path p(n);
            if (p.is_relative())
                p = fs::path(baseDir) / p;
            if (!fs::is_regular_file(p))
                throwError(context, ": mesh file '", p.string(), "' not found");
            return p.string();
        }

        bool geometryToShape(const urdf::GeometrySharedPtr &g, ShapeSpec &shape)
        {
            switch (g->type)
            {
                case urdf::Geometry::BOX:
                {
                    const auto *b = static_cast<const urdf::Box *>(g.get());
                    shape = ShapeSpec{ShapeType::Box, {b->dim.x, b->dim.y, b->dim.z}};
                    return true;
                }
                case urdf::Geometry::SPHERE:
                {
                    const auto *s = static_cast<const urdf::Sphere *>(g.get());
                    shape = ShapeSpec{ShapeType::Sphere, {s->radius}};
                    return true;
                }
                case urdf::Geometry::CYLINDER:
                {
                    const auto *c = static_cast<const urdf::Cylinder *>(g.get());
                    shape = ShapeSpec{ShapeType::Cylinder, {c->length, c->radius}};
                    return true;
                }
                default:
                    return false;
            }
        }

        inline void rotateAbout(const Eigen::Vector3d &axis, int axisKind, double q, Eigen::Matrix3d &R)
        {
            const double c = std::cos(q), s = std::sin(q);
            switch (axisKind)
            {
                case 3:  // +z
                    R << c, -s, 0, s, c, 0, 0, 0, 1;
                    return;
                case -3:  // -z
                    R << c, s, 0, -s, c, 0, 0, 0, 1;
                    return;
                case 2:  // +y
                    R << c, 0, s, 0, 1, 0, -s, 0, c;
                    return;
                case -2:  // -y
                    R << c, 0, -s, 0, 1, 0, s, 0, c;
                    return;
                default:
                    R = Eigen::AngleAxisd(q, axis).toRotationMatrix();
            }
        }

        int axisKindOf(const Eigen::Vector3d &a)
        {
            if ((a - Eigen::Vector3d::UnitZ()).norm() < 1e-12)
                return 3;
            if ((a + Eigen::Vector3d::UnitZ()).norm() < 1e-12)
                return -3;
            if ((a - Eigen::Vector3d::UnitY()).norm() < 1e-12)
                return 2;
            if ((a + Eigen::Vector3d::UnitY()).norm() < 1e-12)
                return -2;
            return 0;
        }
    }  // namespace

    Eigen::Isometry3d basePose(double x, double y, double z, double yaw)
    {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        X.translation() << x, y, z;
        return X;
    }

    std::shared_ptr<const RobotModel> RobotModel::fromUrdfFile(const std::string &path,
                                                               const RobotModelOptions &options)
    {
        std::ifstream in(path);
        if (!in)
            throwError(path, ": cannot open URDF file");
        std::stringstream ss;
        ss << in.rdbuf();
        RobotModelOptions o = options;
        if (!o.hand && o.handFile.empty())
        {
            std::string beside = path;
            if (beside.size() > 5 && beside.compare(beside.size() - 5, 5, ".urdf") == 0)
                beside.resize(beside.size() - 5);
            beside += ".hand.yaml";
            if (std::ifstream(beside).good())
                o.handFile = beside;
        }
        return fromUrdfString(ss.str(), o, path);
    }

    std::shared_ptr<const RobotModel> RobotModel::fromUrdfString(const std::string &xml,
                                                                 const RobotModelOptions &options,
                                                                 const std::string &sourceName)
    {
        if (xml.find_first_not_of(" \t\r\n") == std::string::npos)
            throwError(sourceName, ": URDF is empty");
        if (!options.X_WB.matrix().allFinite() || !std::isfinite(options.handYaw))
            throwError(sourceName, ": robot base pose / hand yaw must be finite");
        urdf::ModelInterfaceSharedPtr urdfModel;
        try
        {
            urdfModel = urdf::parseURDF(xml);
        }
        catch (const std::exception &e)
        {
            throwError(sourceName, ": malformed URDF: ", e.what());
        }
        if (!urdfModel)
            throwError(sourceName, ": malformed URDF (XML or URDF structure error; urdfdom's console output names it)");
        auto root = urdfModel->getRoot();
        if (!root)
            throwError(sourceName, ": URDF has no root link");

        // relative mesh names start from the URDF's directory (a URDF given as a string: the working directory)
        const std::string baseDir = std::filesystem::path(sourceName).has_parent_path() &&
                                            std::filesystem::is_regular_file(sourceName)
                                        ? std::filesystem::path(sourceName).parent_path().string()
                                        : std::string(".");
        std::shared_ptr<RobotModel> model(new RobotModel());
        model->name_ = urdfModel->getName();
        model->source_ = sourceName;
        model->options_ = options;
        const bool builtInHand = !options.hand && options.handFile.empty();
        model->hand_ = options.hand ? *options.hand
                                    : (options.handFile.empty() ? defaultBarrettHand() : loadHandDescription(options.handFile));
        if (builtInHand)
            model->hand_.mountJoint = options.handMountJoint;
        const std::string &mountJoint = model->hand_.mountJoint;

        // Depth-first traversal: parents before children.
        std::map<std::string, int> jointByName;
        std::function<void(const std::string &, int)> walk = [&](const std::string &linkName, int parentJoint) {
            urdf::LinkConstSharedPtr link = urdfModel->getLink(linkName);
            if (!link)
                throwError(sourceName, ": link '", linkName, "' referenced but not defined");
            RobotLink l;
            l.name = link->name;
            l.parentJoint = parentJoint;
            for (const auto &c : link->collision_array)
            {
                if (!c || !c->geometry)
                    continue;
                LinkCollision lc;
                if (c->geometry->type == urdf::Geometry::MESH)
                {
                    const auto *m = static_cast<const urdf::Mesh *>(c->geometry.get());
                    const std::string context = sourceName + ": link '" + link->name + "'";
                    lc.meshFile = resolveMeshFile(m->filename, baseDir, options.packagePath, context);
                    lc.meshScale << m->scale.x, m->scale.y, m->scale.z;
                    if (!lc.meshScale.allFinite() || !(lc.meshScale.minCoeff() > 0.0))
                        throwError(context, ": mesh scale must be finite and > 0");
                    lc.shape = ShapeSpec{ShapeType::Box, {1.0, 1.0, 1.0}};
                }
                else if (!geometryToShape(c->geometry, lc.shape))
                    throwError(sourceName, ": link '", link->name,
                               "': collision geometry must be a box, sphere, cylinder or mesh");
                lc.shape.validate(sourceName + ": link '" + link->name + "' collision geometry");
                lc.X_LS = toIsometry(c->origin);
                l.collisions.push_back(lc);
            }
            const int linkIndex = static_cast<int>(model->links_.size());
            model->links_.push_back(l);
            if (parentJoint >= 0)
                model->joints_[parentJoint].childLink = linkIndex;
            for (const auto &j : link->child_joints)
            {
                RobotJoint rj;
                rj.name = j->name;
                rj.parentLink = linkIndex;
                rj.X_PJ = toIsometry(j->parent_to_joint_origin_transform);
                switch (j->type)
                {
                    case urdf::Joint::FIXED:
                        rj.type = JointType::Fixed;
                        break;
                    case urdf::Joint::REVOLUTE:
                        rj.type = JointType::Revolute;
                        break;
                    case urdf::Joint::CONTINUOUS:
                        rj.type = JointType::Continuous;
                        break;
                    case urdf::Joint::PRISMATIC:
                        rj.type = JointType::Prismatic;
                        break;
                    default:
                        throwError(sourceName, ": joint '", j->name,
                                   "': unsupported joint type (only fixed, revolute, continuous and prismatic)");
                }
                if (rj.type != JointType::Fixed)
                {
                    rj.axis << j->axis.x, j->axis.y, j->axis.z;
                    const double n = rj.axis.norm();
                    if (!(n > 1e-9) || !std::isfinite(n))
                        throwError(sourceName, ": joint '", j->name, "': axis must be a non-zero finite vector");
                    rj.axis /= n;
                    rj.axisKind = axisKindOf(rj.axis);
                    if (rj.type == JointType::Revolute || rj.type == JointType::Prismatic)
                    {
                        if (!j->limits)
                            throwError(sourceName, ": joint '", j->name, "': ",
                                       rj.type == JointType::Revolute ? "revolute" : "prismatic", " joint without <limit>");
                        rj.lower = j->limits->lower;
                        rj.upper = j->limits->upper;
                        rj.velocity = j->limits->velocity;
                        rj.effort = j->limits->effort;
                        if (!std::isfinite(rj.lower) || !std::isfinite(rj.upper) || !(rj.lower <= rj.upper))
                            throwError(sourceName, ": joint '", j->name, "': limit lower ", rj.lower,
                                       " must be <= upper ", rj.upper);
                    }
                    else
                    {
                        rj.lower = -M_PI;
                        rj.upper = M_PI;
                        rj.velocity = j->limits ? j->limits->velocity : 0.0;
                    }
                    if (j->mimic)
                    {
                        rj.mimicMultiplier = j->mimic->multiplier;
                        rj.mimicOffset = j->mimic->offset;
                    }
                }
                if (!mountJoint.empty() && j->name == mountJoint)
                {
                    if (rj.type != JointType::Fixed)
                        throwError(sourceName, ": hand mount joint '", j->name, "' must be fixed");
                    rj.X_PJ = rj.X_PJ * Eigen::AngleAxisd(options.handYaw, Eigen::Vector3d::UnitZ());
                }
                const int ji = static_cast<int>(model->joints_.size());
                jointByName[rj.name] = ji;
                model->joints_.push_back(rj);
                walk(j->child_link_name, ji);
            }
        };
        walk(root->name, -1);

        // Mimic leaders (resolved after all joints are known).
        std::map<int, std::string> mimicLeader;
        for (const auto &kv : urdfModel->joints_)
            if (kv.second && kv.second->mimic)
            {
                auto it = jointByName.find(kv.first);
                if (it != jointByName.end())
                    mimicLeader[it->second] = kv.second->mimic->joint_name;
            }

        // Arm chain: movable joints on the path root -> grasp frame.
        // a grasp frame set in the options wins; at its default the hand description's (if it names one) is used
        const bool optionFrame = options.graspFrame != RobotModelOptions().graspFrame || model->hand_.graspFrame.empty();
        const std::string &graspFrame = optionFrame ? options.graspFrame : model->hand_.graspFrame;
        model->graspFrame_ = model->linkIndex(graspFrame);
        if (model->graspFrame_ < 0)
            throwError(sourceName, ": URDF has no link '", graspFrame, "' (the grasp frame; ",
                       optionFrame ? std::string("set RobotModelOptions::graspFrame")
                                                       : "field 'grasp_frame' of " + model->hand_.source,
                       ")");
        std::vector<int> path;
        for (int l = model->graspFrame_; model->links_[l].parentJoint >= 0;)
        {
            const int j = model->links_[l].parentJoint;
            if (model->joints_[j].type != JointType::Fixed)
                path.push_back(j);
            l = model->joints_[j].parentLink;
        }
        if (static_cast<int>(path.size()) < kMinArmDof || static_cast<int>(path.size()) > kArmDof)
            throwError(sourceName, ": expected ", kMinArmDof, " to ", kArmDof, " movable joints on the chain from '",
                       root->name, "' to '", graspFrame, "', got ", path.size());
        model->armJoints_.assign(path.rbegin(), path.rend());
        // unused entries of the arm vectors: locked at 0, unit velocity (never 0: timings divide by it)
        model->armLower_.setZero();
        model->armUpper_.setZero();
        model->armVelocity_.setOnes();
        for (int i = 0; i < model->armDof(); ++i)
        {
            RobotJoint &j = model->joints_[model->armJoints_[i]];
            if (mimicLeader.count(model->armJoints_[i]))
                throwError(sourceName, ": arm joint '", j.name, "' must not be a mimic joint");
            if (j.type == JointType::Prismatic)
                throwError(sourceName, ": arm joint '", j.name, "' is prismatic: arm joints must be revolute or continuous");
            j.isArm = true;
            j.index = i;
            model->armJointNames_.push_back(j.name);
            model->armLower_[i] = j.lower;
            model->armUpper_[i] = j.upper;
            model->armVelocity_[i] = j.velocity;
            if (!(j.velocity > 0.0))
                throwError(sourceName, ": arm joint '", j.name, "': velocity limit must be > 0, got ", j.velocity);
        }
        for (int j = 0; j < static_cast<int>(model->joints_.size()); ++j)
            if (model->joints_[j].type != JointType::Fixed && !model->joints_[j].isArm)
                model->handJoints_.push_back(j);
        std::sort(model->handJoints_.begin(), model->handJoints_.end(),
                  [&](int a, int b) { return model->joints_[a].name < model->joints_[b].name; });
        for (std::size_t k = 0; k < model->handJoints_.size(); ++k)
            model->joints_[model->handJoints_[k]].index = static_cast<int>(k);
        for (const auto &kv : mimicLeader)
        {
            auto it = jointByName.find(kv.second);
            if (it == jointByName.end())
                throwError(sourceName, ": joint '", model->joints_[kv.first].name, "' mimics unknown joint '",
                           kv.second, "'");
            const RobotJoint &leader = model->joints_[it->second];
            if (leader.isArm || leader.type == JointType::Fixed)
                throwError(sourceName, ": joint '", model->joints_[kv.first].name,
                           "' must mimic a movable hand joint, not '", kv.second, "'");
            model->joints_[kv.first].mimicIndex = leader.index;
        }
        // a mimic of a mimic is folded into the first leader that is not one (applyMimic() then needs no order); a
        // cycle has no such leader and is an error naming it
        std::vector<std::tuple<int, int, double, double>> folded;  // joint, leader hand index, multiplier, offset
        for (const auto &kv : mimicLeader)
        {
            std::vector<int> chain{kv.first};
            double multiplier = model->joints_[kv.first].mimicMultiplier, offset = model->joints_[kv.first].mimicOffset;
            int lead = jointByName.at(kv.second);
            while (mimicLeader.count(lead))
            {
                if (std::find(chain.begin(), chain.end(), lead) != chain.end())
                {
                    std::string names;
                    for (int j : chain)
                        names += "'" + model->joints_[j].name + "' -> ";
                    throwError(sourceName, ": mimic cycle: ", names, "'", model->joints_[lead].name, "'");
                }
                chain.push_back(lead);
                // q = m q_lead + o with q_lead = m' q_next + o'
                offset += multiplier * model->joints_[lead].mimicOffset;
                multiplier *= model->joints_[lead].mimicMultiplier;
                lead = jointByName.at(mimicLeader.at(lead));
            }
            if (chain.size() > 1)
                folded.emplace_back(kv.first, model->joints_[lead].index, multiplier, offset);
        }
        for (const auto &[joint, leader, multiplier, offset] : folded)
        {
            model->joints_[joint].mimicIndex = leader;
            model->joints_[joint].mimicMultiplier = multiplier;
            model->joints_[joint].mimicOffset = offset;
        }

        // Hand links: descendants of the hand mount joint (or, without one, links with the prefix).
        auto mount = mountJoint.empty() ? jointByName.end() : jointByName.find(mountJoint);
        if (!builtInHand && !mountJoint.empty() && mount == jointByName.end())
            throwError(model->hand_.source, ": field 'mount_joint': the URDF (", sourceName, ") has no joint '", mountJoint,
                       "'");
        for (std::size_t l = 0; l < model->links_.size(); ++l)
        {
            RobotLink &link = model->links_[l];
            if (mount != jointByName.end())
            {
                for (int k = static_cast<int>(l); model->links_[k].parentJoint >= 0;)
                {
                    const int j = model->links_[k].parentJoint;
                    if (j == mount->second)
                    {
                        link.isHand = true;
                        break;
                    }
                    k = model->joints_[j].parentLink;
                }
            }
            else if (!builtInHand)
            {
                // no mount joint: the palm link and its descendants
                for (int k = static_cast<int>(l);; k = model->joints_[model->links_[k].parentJoint].parentLink)
                {
                    if (model->links_[k].name == model->hand_.palmLink)
                    {
                        link.isHand = true;
                        break;
                    }
                    if (model->links_[k].parentJoint < 0)
                        break;
                }
            }
            else if (!options.handLinkPrefix.empty())
                link.isHand = link.name.rfind(options.handLinkPrefix, 0) == 0;
        }
        model->resolveHand(jointByName, !builtInHand);
        return model;
    }

    void RobotModel::resolveHand(const std::map<std::string, int> &jointByName, bool fromFile)
    {
        HandDescription &h = hand_;
        // the built-in description names the BH8-280's joints: a robot without them simply has no known hand
        auto fail = [&](const std::string &field, const std::string &what) {
            throwError(h.source, ": field '", field, "': ", what, " (URDF ", source_, ")");
        };
        auto joint = [&](const std::string &name, const std::string &field) {
            auto it = jointByName.find(name);
            if (it == jointByName.end())
                fail(field, "the URDF has no joint '" + name + "'");
            const RobotJoint &j = joints_[it->second];
            if (j.type == JointType::Fixed)
                fail(field, "joint '" + name + "' is fixed: a hand joint must move");
            if (j.isArm)
                fail(field, "joint '" + name + "' belongs to the arm chain");
            return it->second;
        };
        if (!fromFile && linkIndex(h.palmLink) < 0)
        {
            hand_ = HandDescription();  // no hand the built-in description knows: resolved on demand (HandModel)
            hand_.fingers.clear();
            hand_.palmLinkId = -1;
            return;
        }
        h.palmLinkId = linkIndex(h.palmLink);
        if (h.palmLinkId < 0)
            fail("palm_link", "the URDF has no link '" + h.palmLink + "'");
        if (!links_[h.palmLinkId].isHand)
            links_[h.palmLinkId].isHand = true;
        std::vector<int> fingerLinks;
        for (std::size_t i = 0; i < h.fingers.size(); ++i)
        {
            FingerDescription &f = h.fingers[i];
            const std::string field = "fingers[" + std::to_string(i) + "].joints";
            f.jointIds.clear();
            f.linkIds.clear();
            for (std::size_t k = 0; k < f.joints.size(); ++k)
            {
                const int j = joint(f.joints[k], field);
                if (k > 0 && joints_[j].parentLink != joints_[f.jointIds.back()].childLink)
                    fail(field, "not a chain: joint '" + f.joints[k] + "' is not attached to the link of '" +
                                    f.joints[k - 1] + "'");
                f.jointIds.push_back(j);
                f.linkIds.push_back(joints_[j].childLink);
                if (!links_[joints_[j].childLink].isHand)
                    fail(field, "joint '" + f.joints[k] + "' does not move a link of the hand (below palm_link '" +
                                    h.palmLink + "')");
            }
            // links fixed to the finger's links move with them
            for (std::size_t k = 0; k < f.linkIds.size(); ++k)
                for (std::size_t jj = 0; jj < joints_.size(); ++jj)
                    if (joints_[jj].type == JointType::Fixed && joints_[jj].parentLink == f.linkIds[k])
                        f.linkIds.push_back(joints_[jj].childLink);
            fingerLinks.insert(fingerLinks.end(), f.linkIds.begin(), f.linkIds.end());
        }
        for (std::size_t i = 0; i < h.fingers.size(); ++i)
            for (std::size_t k = i + 1; k < h.fingers.size(); ++k)
                for (int a : h.fingers[i].jointIds)
                    for (int b : h.fingers[k].jointIds)
                        if (a == b)
                            fail("fingers", "joint '" + joints_[a].name + "' is in two fingers");
        // < 0 (the built-in BH8-280): the proximal joints open down to the URDF's lower limit where that is below 0
        if (h.maxOpening < 0.0)
        {
            double open = h.fingers.empty() ? 0.0 : std::numeric_limits<double>::infinity();
            for (const FingerDescription &f : h.fingers)
                open = std::min(open, std::max(0.0, -joints_[f.jointIds.front()].lower));
            h.maxOpening = h.family == HandFamily::Barrett ? open : 0.0;
        }
        if (h.maxOpening > 0.0)
        {
            if (h.family != HandFamily::Barrett)
                fail("max_opening", "only the barrett family opens its fingers beyond the open hand (got " +
                                        std::to_string(h.maxOpening) + " rad)");
            for (const FingerDescription &f : h.fingers)
            {
                const RobotJoint &j = joints_[f.jointIds.front()];
                if (j.upper - j.lower < h.maxOpening)
                    fail("max_opening", std::to_string(h.maxOpening) + " rad is more than the range of joint '" +
                                            j.name + "' (" + std::to_string(j.upper - j.lower) + " rad)");
            }
        }
        h.preshapeJointIds.clear();
        for (std::size_t k = 0; k < h.preshapeJoints.size(); ++k)
            h.preshapeJointIds.push_back(joint(h.preshapeJoints[k], "preshape.joints[" + std::to_string(k) + "]"));
        h.contactLinkIds.clear();
        if (h.contactLinks.empty())
        {
            h.contactLinkIds.push_back(h.palmLinkId);
            h.contactLinkIds.insert(h.contactLinkIds.end(), fingerLinks.begin(), fingerLinks.end());
        }
        else
            for (std::size_t k = 0; k < h.contactLinks.size(); ++k)
            {
                const int l = linkIndex(h.contactLinks[k]);
                if (l < 0)
                    fail("contact_links[" + std::to_string(k) + "]", "the URDF has no link '" + h.contactLinks[k] + "'");
                if (!links_[l].isHand)
                    fail("contact_links[" + std::to_string(k) + "]", "link '" + h.contactLinks[k] + "' is not part of the hand");
                h.contactLinkIds.push_back(l);
            }
        if (!h.acceleration.empty() && static_cast<int>(h.acceleration.size()) != armDof())
            fail("acceleration", "expected " + std::to_string(armDof()) + " arm joint limits, got " +
                                     std::to_string(h.acceleration.size()));
        if (!h.ready.empty())
        {
            if (static_cast<int>(h.ready.size()) != armDof())
                fail("ready", "expected " + std::to_string(armDof()) + " arm joint values, got " +
                                  std::to_string(h.ready.size()));
            ArmVector q = ArmVector::Zero();
            for (int i = 0; i < armDof(); ++i)
                q[i] = h.ready[static_cast<std::size_t>(i)];
            if (!withinArmLimits(q))
                fail("ready", "outside the arm's joint limits");
        }
    }

    int RobotModel::linkIndex(const std::string &name) const
    {
        for (std::size_t i = 0; i < links_.size(); ++i)
            if (links_[i].name == name)
                return static_cast<int>(i);
        return -1;
    }

    int RobotModel::requireLink(const std::string &name) const
    {
        const int i = linkIndex(name);
        if (i < 0)
        {
            std::ostringstream known;
            for (std::size_t k = 0; k < links_.size(); ++k)
                known << (k ? ", " : "") << links_[k].name;
            throwError(source_, ": unknown link '", name, "' (known: ", known.str(), ")");
        }
        return i;
    }

    int RobotModel::handJointIndex(const std::string &jointName) const
    {
        for (int j : handJoints_)
            if (joints_[j].name == jointName)
                return joints_[j].index;
        return -1;
    }

    void RobotModel::applyMimic(Eigen::VectorXd &qHand) const
    {
        for (int j : handJoints_)
        {
            const RobotJoint &rj = joints_[j];
            if (rj.mimicIndex >= 0)
                qHand[rj.index] = rj.mimicMultiplier * qHand[rj.mimicIndex] + rj.mimicOffset;
        }
    }

    Eigen::VectorXd RobotModel::openHand() const
    {
        Eigen::VectorXd q(handDof());
        for (int j : handJoints_)
        {
            const RobotJoint &rj = joints_[j];
            q[rj.index] = std::min(std::max(0.0, rj.lower), rj.upper);
        }
        // finger joints at the limit they close away from, moved inward by the opening a preshape may add
        for (const FingerDescription &f : hand_.fingers)
            for (std::size_t k = 0; k < f.jointIds.size(); ++k)
            {
                const RobotJoint &j = joints_[f.jointIds[k]];
                const double inward = hand_.maxOpening * f.coupling[k] / f.coupling.front();
                q[j.index] = f.closeDirection > 0 ? std::min(j.lower + inward, j.upper)
                                                  : std::max(j.upper - inward, j.lower);
            }
        applyMimic(q);
        return q;
    }

    bool RobotModel::withinArmLimits(const ArmVector &q) const
    {
        for (int i = 0; i < armDof(); ++i)
            if (!std::isfinite(q[i]) || q[i] < armLower_[i] || q[i] > armUpper_[i])
                return false;
        return true;
    }

    std::string RobotModel::summary() const
    {
        std::ostringstream os;
        os << "robot '" << name_ << "' from " << source_ << ": " << links_.size() << " links, " << joints_.size()
           << " joints (" << armDof() << " arm, " << handJoints_.size() << " hand)\n";
        const Eigen::Vector3d p = options_.X_WB.translation();
        os << "  base at (" << p.x() << ", " << p.y() << ", " << p.z() << "), hand yaw " << options_.handYaw
           << " rad, grasp frame '" << links_[graspFrame_].name << "'\n";
        os << "  arm joints (lower .. upper rad, max velocity rad/s):\n";
        for (int i = 0; i < armDof(); ++i)
            os << "    " << armJointNames_[i] << ": " << armLower_[i] << " .. " << armUpper_[i] << ", "
               << armVelocity_[i] << "\n";
        os << "  hand joints:";
        for (int j : handJoints_)
        {
            os << " " << joints_[j].name;
            if (joints_[j].mimicIndex >= 0)
                os << "(mimic)";
        }
        os << "\n";
        return os.str();
    }

    RobotData::RobotData(const RobotModel &model)
      : X_WL(model.links().size(), Eigen::Isometry3d::Identity())
      , qArm(ArmVector::Zero())
      , qHand(Eigen::VectorXd::Zero(model.handDof()))
    {
    }

    namespace
    {
        template <bool ArmOnly>
        void runFk(const RobotModel &model, RobotData &data, const ArmVector &qArm, const Eigen::VectorXd *qHand)
        {
            const auto &joints = model.joints();
            const auto &links = model.links();
            data.X_WL[0] = model.basePose();
            Eigen::Matrix3d R;
            for (const RobotJoint &j : joints)
            {
                if (ArmOnly && links[j.childLink].isHand && j.type != JointType::Fixed)
                    continue;
                const Eigen::Isometry3d &X_WP = data.X_WL[j.parentLink];
                Eigen::Isometry3d &X_WC = data.X_WL[j.childLink];
                X_WC = X_WP * j.X_PJ;
                if (j.type == JointType::Fixed)
                    continue;
                const double q = j.isArm ? qArm[j.index] : (*qHand)[j.index];
                if (j.type == JointType::Prismatic)
                {
                    X_WC.translation() += X_WC.linear() * (q * j.axis);
                    continue;
                }
                rotateAbout(j.axis, j.axisKind, q, R);
                X_WC.linear() = X_WC.linear() * R;
            }
        }
    }  // namespace

    Eigen::Isometry3d jointTransform(const RobotJoint &joint, double q)
    {
        Eigen::Isometry3d X = joint.X_PJ;
        if (joint.type == JointType::Fixed)
            return X;
        if (joint.type == JointType::Prismatic)
        {
            X.translation() += X.linear() * (q * joint.axis);
            return X;
        }
        Eigen::Matrix3d R;
        rotateAbout(joint.axis, joint.axisKind, q, R);
        X.linear() = X.linear() * R;
        return X;
    }

    void forwardKinematics(const RobotModel &model, RobotData &data, const ArmVector &qArm,
                           const Eigen::VectorXd &qHand)
    {
        runFk<false>(model, data, qArm, &qHand);
        data.qArm = qArm;
        data.qHand = qHand;
    }

    void armForwardKinematics(const RobotModel &model, RobotData &data, const ArmVector &qArm)
    {
        runFk<true>(model, data, qArm, nullptr);
        data.qArm = qArm;
    }

    void computeFrameJacobian(const RobotModel &model, const RobotData &data, FrameIndex frame, Jacobian6 &J)
    {
        const Eigen::Vector3d p = data.X_WL[frame].translation();
        for (int i = model.armDof(); i < kArmDof; ++i)
            J.col(i).setZero();
        for (int i = 0; i < model.armDof(); ++i)
        {
            const RobotJoint &j = model.joints()[model.armJoints()[i]];
            const Eigen::Isometry3d &X_WJ = data.X_WL[j.childLink];
            const Eigen::Vector3d z = X_WJ.linear() * j.axis;
            J.block<3, 1>(0, i) = z.cross(p - X_WJ.translation());
            J.block<3, 1>(3, i) = z;
        }
    }

    Eigen::Matrix<double, 6, 1> poseError(const Eigen::Isometry3d &current, const Eigen::Isometry3d &desired)
    {
        Eigen::Matrix<double, 6, 1> e;
        e.head<3>() = desired.translation() - current.translation();
        const Eigen::AngleAxisd aa(Eigen::Matrix3d(desired.linear() * current.linear().transpose()));
        e.tail<3>() = aa.angle() * aa.axis();
        return e;
    }

    double poseDistance(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, double rotationWeight)
    {
        const double dp = (a.translation() - b.translation()).norm();
        const Eigen::AngleAxisd aa(Eigen::Matrix3d(a.linear().transpose() * b.linear()));
        return dp + rotationWeight * std::abs(aa.angle());
    }
}  // namespace ompl_grasp
