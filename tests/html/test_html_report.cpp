/* Tests for the self-contained HTML plan report (examples/tools/HtmlReport.h). */
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "../../examples/tools/HtmlReport.h"
#include "../test_common.h"
#include "sample_record.h"

using ompl_grasp::tools::PlanRecord;
using ompl_grasp::tools::writeHtmlReport;

namespace
{
    const double kNaN = std::numeric_limits<double>::quiet_NaN();

    std::string tempPath(const std::string &name)
    {
        return ::testing::TempDir() + "ompl_grasp_html_" + std::to_string(::getpid()) + "_" + name;
    }

    std::string writeAndRead(const PlanRecord &record, const std::string &name)
    {
        const std::string path = tempPath(name);
        writeHtmlReport(record, path);
        std::string html = ompl_grasp_test::readFile(path);
        std::remove(path.c_str());
        return html;
    }

    std::string threeDir()
    {
        const char *env = std::getenv("OMPL_GRASP_THREEJS_DIR");
        return env != nullptr && env[0] != '\0' ? env : "/usr/share/javascript/three";
    }

    /** Sets OMPL_GRASP_THREEJS_DIR for the scope of the object and restores it afterwards. */
    class ScopedThreeDir
    {
    public:
        explicit ScopedThreeDir(const std::string &dir)
        {
            const char *old = std::getenv("OMPL_GRASP_THREEJS_DIR");
            hadOld_ = old != nullptr;
            if (hadOld_)
                old_ = old;
            ::setenv("OMPL_GRASP_THREEJS_DIR", dir.c_str(), 1);
        }
        ~ScopedThreeDir()
        {
            if (hadOld_)
                ::setenv("OMPL_GRASP_THREEJS_DIR", old_.c_str(), 1);
            else
                ::unsetenv("OMPL_GRASP_THREEJS_DIR");
        }

    private:
        bool hadOld_ = false;
        std::string old_;
    };

    /** The numbers of the JSON array that follows \a key (e.g. "\"t\":[") in \a html. */
    std::vector<double> jsonArrayAfter(const std::string &html, const std::string &key)
    {
        std::vector<double> values;
        const std::size_t start = html.find(key);
        if (start == std::string::npos)
            return values;
        const std::size_t end = html.find(']', start);
        std::string body = html.substr(start + key.size(), end - start - key.size());
        std::stringstream ss(body);
        std::string item;
        while (std::getline(ss, item, ','))
            if (!item.empty())
                values.push_back(std::stod(item));
        return values;
    }

    bool contains(const std::string &html, const std::string &s)
    {
        return html.find(s) != std::string::npos;
    }
}  // namespace

TEST(HtmlReport, WritesOneSelfContainedPage)
{
    const std::string path = tempPath("page.html");
    writeHtmlReport(ompl_grasp_test::sampleRecord(), path);
    struct stat st;
    ASSERT_EQ(::stat(path.c_str(), &st), 0) << path;
    EXPECT_GT(st.st_size, 800000);
    const std::string html = ompl_grasp_test::readFile(path);
    std::remove(path.c_str());

    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_TRUE(contains(html, "</html>"));
    // nothing loaded from the network (three.js itself contains namespace URIs, never as src/href)
    EXPECT_FALSE(std::regex_search(html, std::regex(R"((src|href)\s*=\s*["']?\s*(https?:)?//)", std::regex::icase)));
    EXPECT_FALSE(std::regex_search(html, std::regex(R"(<script[^>]*\ssrc\s*=)", std::regex::icase)));
    EXPECT_FALSE(std::regex_search(html, std::regex(R"(<link\b)", std::regex::icase)));
    // three.js and OrbitControls inlined verbatim
    const std::string three = ompl_grasp_test::readFile(threeDir() + "/three.min.js");
    const std::string orbit = ompl_grasp_test::readFile(threeDir() + "/examples/js/controls/OrbitControls.js");
    ASSERT_FALSE(three.empty());
    ASSERT_FALSE(orbit.empty());
    EXPECT_TRUE(contains(html, three));
    EXPECT_TRUE(contains(html, orbit));
    EXPECT_TRUE(contains(html, "var OMPL_GRASP_DATA = {"));
    EXPECT_TRUE(contains(html, "data-status=\"loading\""));
}

TEST(HtmlReport, PanelShowsTheNumbers)
{
    const std::string html = writeAndRead(ompl_grasp_test::sampleRecord(), "panel.html");
    EXPECT_TRUE(contains(html, ">SUCCESS</div>"));
    EXPECT_TRUE(contains(html, "<th>planner</th><td>BiGraspRRT</td>"));
    EXPECT_TRUE(contains(html, "<th>target</th><td>Can1</td>"));
    EXPECT_TRUE(contains(html, "<th>seed</th><td>42</td>"));
    EXPECT_TRUE(contains(html, "<th>time limit</th><td>10 s</td>"));
    EXPECT_TRUE(contains(html, "<b id=\"plan-time\">1.25 s</b>"));
    // breakdown: legend values and shares of the 1.25 s plan time, bar segments in the same order
    EXPECT_TRUE(contains(html, "RRT</th><td>0.5 s (40.00%)</td>"));
    EXPECT_TRUE(contains(html, "approach</th><td>0.25 s (20.00%)</td>"));
    EXPECT_TRUE(contains(html, "scoring</th><td>0.125 s (10.00%)</td>"));
    EXPECT_TRUE(contains(html, "IK</th><td>0.0625 s (5.00%)</td>"));
    EXPECT_TRUE(contains(html, "other</th><td>0.3125 s (25.00%)</td>"));
    EXPECT_TRUE(std::regex_search(html, std::regex("id=\"time-bar\"><span style=\"width:40.00%[^>]*></span>"
                                                   "<span style=\"width:20.00%[^>]*></span>"
                                                   "<span style=\"width:10.00%[^>]*></span>"
                                                   "<span style=\"width:5.00%[^>]*></span>"
                                                   "<span style=\"width:25.00%[^>]*></span></div>")));
    EXPECT_TRUE(contains(html, "<th>grasp attempts</th><td>17</td>"));
    EXPECT_TRUE(contains(html, "<th>quality</th><td>0.1234 (epsilon)</td>"));
    EXPECT_TRUE(contains(html, "<th>contacts</th><td>3</td>"));
    EXPECT_TRUE(contains(html, "<th>force closure</th><td>yes</td>"));
    EXPECT_TRUE(contains(html, "<th>path length</th><td>2.345 rad</td>"));
    EXPECT_TRUE(contains(html, "<th>duration</th><td>0.98 s</td>"));
    EXPECT_TRUE(contains(html, "<th>arm motion</th><td>0.6789 s</td>"));
    EXPECT_TRUE(contains(html, "<th>lower bound</th><td>0.5123 s</td>"));
    EXPECT_TRUE(contains(html, "<th>arm motion / bound</th><td>1.325</td>"));
    EXPECT_TRUE(contains(html, "<th>grasp-frame points</th><td>300 vertices</td>"));
    EXPECT_TRUE(contains(html, "<th>range</th><td>0.5</td>"));
    EXPECT_FALSE(contains(html, "<h2>Physics</h2>"));
}

TEST(HtmlReport, PanelShowsFailurePhysicsAndNonFiniteNumbers)
{
    PlanRecord r = ompl_grasp_test::sampleRecord();
    r.success = false;
    r.reason = "no grasp found <in time> & \"gave up\"";
    r.grasp.quality = kNaN;
    r.timeIk = kNaN;
    r.physicsRan = true;
    r.physicsPass = false;
    r.physicsLifted = true;
    r.physicsDrift = 0.0312;
    r.physicsReason = "object slipped";
    const std::string html = writeAndRead(r, "failure.html");
    EXPECT_TRUE(contains(html, ">FAILED: no grasp found &lt;in time&gt; &amp; &quot;gave up&quot;</div>"));
    EXPECT_TRUE(contains(html, "<th>quality</th><td>n/a (epsilon)</td>"));
    EXPECT_TRUE(contains(html, "IK</th><td>n/a s (0.00%)</td>"));
    EXPECT_TRUE(contains(html, "<h2>Physics</h2>"));
    EXPECT_TRUE(contains(html, "<th>result</th><td>fail</td>"));
    EXPECT_TRUE(contains(html, "<th>drift</th><td>0.0312 m</td>"));
    EXPECT_TRUE(contains(html, "<th>reason</th><td>object slipped</td>"));
}

TEST(HtmlReport, EmbedsSceneRobotGraspAndTree)
{
    const std::string html = writeAndRead(ompl_grasp_test::sampleRecord(), "data.html");
    // all seven primitive types
    for (const char *type : {"box", "sphere", "cylinder", "cone", "ellipsoid", "capsule", "truncated_cone"})
        EXPECT_TRUE(contains(html, std::string("\"t\":\"") + type + "\",\"d\":[")) << type;
    EXPECT_TRUE(contains(html, "{\"id\":\"Can1\",\"prims\":[{\"t\":\"cylinder\",\"d\":[0.12,0.033],"
                               "\"X\":{\"p\":[0.6,0.1,0.46],\"q\":[0,0,0,1]}}]}"));
    EXPECT_TRUE(contains(html, "\"target\":\"Can1\""));
    // a mesh obstacle as its triangles, a plane as a thin 3 m box with its top face on the plane (z = 0)
    EXPECT_TRUE(contains(html, "{\"id\":\"bracket\",\"prims\":[{\"t\":\"mesh\",\"v\":[0,0,0,0.1,0,0,0,0.1,0,0,0,0.1],"
                               "\"f\":[0,2,1,0,1,3,0,3,2,1,2,3],\"X\":"));
    EXPECT_TRUE(contains(html, "{\"id\":\"floor\",\"prims\":[{\"t\":\"box\",\"d\":[3,3,0.002],"
                               "\"X\":{\"p\":[0,0,-0.001],"));
    EXPECT_TRUE(contains(html, "{\"name\":\"bh_palm\",\"t\":\"box\",\"d\":[0.08,0.08,0.04]}"));
    // 50 samples at 50 Hz (0..0.98 s) are thinned to 25 fps plus the last sample
    const std::vector<double> t = jsonArrayAfter(html, "\"frames\":{\"t\":[");
    ASSERT_EQ(t.size(), 26u);
    EXPECT_DOUBLE_EQ(t.front(), 0.0);
    EXPECT_NEAR(t.back(), 0.98, 1e-12);
    for (std::size_t i = 1; i + 1 < t.size(); ++i)  // the last step (to the final sample) may be shorter
        EXPECT_GE(t[i] - t[i - 1], 1.0 / 30.0 - 1e-9) << i;
    // 7 links x 7 values per frame, integers in 1e-4 units; the first link's first pose is (0, 0, 0.15)
    const std::vector<double> poses = jsonArrayAfter(html, "\"pose\":[");
    ASSERT_EQ(poses.size(), 26u * 7u * 7u);
    EXPECT_EQ(poses[0], 0.0);
    EXPECT_EQ(poses[1], 0.0);
    EXPECT_EQ(poses[2], 1500.0);
    for (double v : poses)
        EXPECT_EQ(v, std::round(v));
    // the last frame is the last sample: the palm (link 3) at its final position
    const ompl_grasp::tools::PlanRecord r = ompl_grasp_test::sampleRecord();
    const Eigen::Vector3d palm = r.links[3].X_WS.back().translation();
    const std::size_t a = (25 * 7 + 3) * 7;
    EXPECT_EQ(poses[a], std::round(palm.x() * 1e4));
    EXPECT_EQ(poses[a + 1], std::round(palm.y() * 1e4));
    EXPECT_EQ(poses[a + 2], std::round(palm.z() * 1e4));
    // contacts and tree
    const Eigen::Vector3d &c0 = r.grasp.contacts[0].position;
    std::ostringstream contact;
    contact.precision(9);
    contact << "{\"p\":[" << c0.x() << "," << c0.y() << "," << c0.z() << "]";
    EXPECT_TRUE(contains(html, contact.str())) << contact.str();
    EXPECT_EQ(jsonArrayAfter(html, "\"tree\":[").size(), 300u * 3u);
    EXPECT_TRUE(contains(html, "\"phases\":[{\"name\":\"approach\""));
}

TEST(HtmlReport, FiveSecondsAt100HzStaysSmall)
{
    // 501 samples at 100 Hz, 40 robot primitives, 30000 tree points
    const PlanRecord r = ompl_grasp_test::sampleRecord(501, 0.01, 30000, 33);
    const std::string html = writeAndRead(r, "big.html");
    EXPECT_LT(html.size(), 3u * 1024u * 1024u);
    const std::vector<double> t = jsonArrayAfter(html, "\"frames\":{\"t\":[");
    EXPECT_LE(t.size(), 5u * 30u + 2u);
    EXPECT_GE(t.size(), 5u * 20u);
    EXPECT_NEAR(t.back(), 5.0, 1e-9);
    EXPECT_EQ(jsonArrayAfter(html, "\"pose\":[").size(), t.size() * 40u * 7u);
    // the tree is thinned to at most 20000 points, and the panel says so
    const std::size_t shown = jsonArrayAfter(html, "\"tree\":[").size() / 3;
    EXPECT_LE(shown, 20000u);
    EXPECT_GT(shown, 10000u);
    EXPECT_TRUE(contains(html, "30000 vertices (showing " + std::to_string(shown) + ")"));
}

TEST(HtmlReport, WithoutTrajectoryDrawsStaticRobotOrNone)
{
    PlanRecord r = ompl_grasp_test::sampleRecord();
    r.trajectory.points.clear();
    for (auto &link : r.links)
        link.X_WS.resize(1);
    r.links[2].X_WS.clear();  // not drawn
    std::string html = writeAndRead(r, "static.html");
    EXPECT_TRUE(contains(html, "\"frames\":{\"t\":[0],\"drawn\":[1,1,0,1,1,1,1],\"pose\":["));
    EXPECT_EQ(jsonArrayAfter(html, "\"pose\":[").size(), 7u * 7u);

    r.links.clear();
    r.objects.clear();
    r.treePoints.clear();
    r.grasp = ompl_grasp::GraspResult();
    html = writeAndRead(r, "empty.html");
    EXPECT_TRUE(contains(html, "\"frames\":{\"t\":[],\"drawn\":[],\"pose\":[]}"));
    EXPECT_TRUE(contains(html, "<th>contacts</th><td>0</td>"));
}

TEST(HtmlReport, FailedPlanShowsRobotTargetAndFoundGrasps)
{
    PlanRecord r = ompl_grasp_test::sampleRecord();
    r.success = false;
    r.reason = "found 2 grasp(s) but no collision-free path to one";
    r.trajectory = ompl_grasp::Trajectory();
    r.grasp = ompl_grasp::GraspResult();
    for (auto &link : r.links)
        link.X_WS.resize(1);
    r.foundGrasps = ompl_grasp_test::sampleFoundGrasps(r);
    const std::string html = writeAndRead(r, "failed.html");
    EXPECT_TRUE(contains(html, "\"success\":false"));
    EXPECT_TRUE(contains(html, "\"frames\":{\"t\":[0],\"drawn\":[1,1,1,1,1,1,1],\"pose\":["));
    EXPECT_TRUE(contains(html, "\"found\":[{\"X\":"));
    EXPECT_TRUE(contains(html, "\"hand\":[{\"i\":3,"));
    EXPECT_TRUE(contains(html, "<th>grasps found</th><td>2 (drawn as blue hands)</td>"));
    EXPECT_TRUE(contains(html, "target-marker"));
    // a successful page has no found grasps and says so
    const std::string ok = writeAndRead(ompl_grasp_test::sampleRecord(), "ok.html");
    EXPECT_TRUE(contains(ok, "\"success\":true"));
    EXPECT_TRUE(contains(ok, "\"found\":[]"));
    EXPECT_FALSE(contains(ok, "<th>grasps found</th>"));
}

TEST(HtmlReport, StringsCannotBreakOutOfTheScript)
{
    PlanRecord r = ompl_grasp_test::sampleRecord();
    r.objects[0].id = "</script><script>alert(1)</script>";
    r.target = r.objects[0].id;
    r.links[0].link = "a\"b\\c\n";
    const std::string html = writeAndRead(r, "escape.html");
    EXPECT_FALSE(contains(html, "alert(1)</script>"));
    EXPECT_TRUE(contains(html, "\"id\":\"\\u003c/script\\u003e\\u003cscript\\u003ealert(1)\\u003c/script\\u003e\""));
    EXPECT_TRUE(contains(html, "{\"name\":\"a\\\"b\\\\c\\u000a\""));
    EXPECT_TRUE(contains(html, "<th>target</th><td>&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;</td>"));
}

TEST(HtmlReport, MissingThreeJsThrows)
{
    const std::string dir = tempPath("three_dir");
    ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
    const std::string out = tempPath("never.html");
    {
        ScopedThreeDir env(dir);
        EXPECT_ERROR_MATCHES(writeHtmlReport(ompl_grasp_test::sampleRecord(), out),
                             "three.js not found: cannot read '.*three_dir/three.min.js' \\(from OMPL_GRASP_THREEJS_DIR\\)");
        // three.min.js present, OrbitControls missing
        const std::string fake = dir + "/three.min.js";
        std::ofstream(fake) << "var THREE = {};\n";
        EXPECT_ERROR_MATCHES(writeHtmlReport(ompl_grasp_test::sampleRecord(), out),
                             "OrbitControls not found: cannot read '.*examples/js/controls/OrbitControls.js' or "
                             "'.*three_dir/OrbitControls.js'");
        // both present (flat layout) but one would end the script element early
        const std::string orbit = dir + "/OrbitControls.js";
        std::ofstream(orbit) << "var s = '</SCRIPT>';\n";
        EXPECT_ERROR_MATCHES(writeHtmlReport(ompl_grasp_test::sampleRecord(), out), "contains '</script'");
        // a harmless flat layout works
        std::ofstream(orbit) << "THREE.OrbitControls = function () {};\n";
        EXPECT_NO_THROW(writeHtmlReport(ompl_grasp_test::sampleRecord(), out));
        EXPECT_TRUE(contains(ompl_grasp_test::readFile(out), "THREE.OrbitControls = function () {};"));
        std::remove(out.c_str());
        std::remove(fake.c_str());
        std::remove(orbit.c_str());
    }
    ::rmdir(dir.c_str());
    std::ifstream never(out);
    EXPECT_FALSE(never.good());
}

TEST(HtmlReport, UnwritablePathThrows)
{
    EXPECT_ERROR_MATCHES(writeHtmlReport(ompl_grasp_test::sampleRecord(), "/nonexistent_dir_ompl_grasp/report.html"),
                         "writeHtmlReport: cannot write '/nonexistent_dir_ompl_grasp/report.html': ");
}

TEST(HtmlReport, BadRecordThrowsNamingTheField)
{
    const PlanRecord good = ompl_grasp_test::sampleRecord();
    const std::string out = tempPath("bad.html");
    {
        PlanRecord r = good;
        r.links[2].X_WS.pop_back();
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.links\\[2\\] \\('forearm'\\).X_WS: expected 50 poses "
                                                      "\\(one per trajectory sample\\), got 49");
    }
    {
        PlanRecord r = good;
        r.trajectory.points.clear();
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out),
                             "PlanRecord.links\\[0\\] \\('base'\\).X_WS: expected 0 or 1 poses without a trajectory, got 50");
    }
    {
        PlanRecord r = good;
        r.links[1].shape.dimensions = {0.3};
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.links\\[1\\] \\('upper_arm'\\).shape: capsule expects 2");
    }
    {
        PlanRecord r = good;
        r.objects[2].primitives[3].shape.dimensions[1] = -0.1;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.objects\\[2\\] \\('shelf'\\).primitives\\[3\\].shape: "
                                                      "capsule dimension \\[1\\]");
    }
    {
        PlanRecord r = good;
        r.objects[1].primitives[0].X_WS.translation().x() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out),
                             "PlanRecord.objects\\[1\\] \\('Can1'\\).primitives\\[0\\].X_WS: pose must be finite");
    }
    {
        PlanRecord r = good;
        r.links[4].X_WS[7].linear()(0, 0) = std::numeric_limits<double>::infinity();
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out),
                             "PlanRecord.links\\[4\\] \\('bh_finger_1'\\).X_WS\\[7\\]: pose must be finite");
    }
    {
        PlanRecord r = good;
        r.trajectory.points[3].t = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.trajectory.points\\[3\\].t: time must be finite");
    }
    {
        PlanRecord r = good;
        r.trajectory.points[5].t = 0.01;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out),
                             "PlanRecord.trajectory.points\\[5\\].t: times must not decrease, got 0.01 after 0.08");
    }
    {
        PlanRecord r = good;
        r.grasp.contacts[1].position.z() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.grasp.contacts\\[1\\].position: must be finite");
    }
    {
        PlanRecord r = good;
        r.grasp.contacts[2].normal.x() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.grasp.contacts\\[2\\].normal: must be finite");
    }
    {
        PlanRecord r = good;
        r.grasp.X_WG.translation().y() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.grasp.X_WG: pose must be finite");
    }
    {
        PlanRecord r = good;
        r.treePoints[10].y() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.treePoints\\[10\\]: must be finite");
    }
    {
        PlanRecord r = good;
        r.foundGrasps = ompl_grasp_test::sampleFoundGrasps(r);
        r.foundGrasps[1].hand[2].first = 99;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out),
                             "PlanRecord.foundGrasps\\[1\\].hand\\[2\\]: link index 99 not below links.size\\(\\) 7");
    }
    {
        PlanRecord r = good;
        r.foundGrasps = ompl_grasp_test::sampleFoundGrasps(r);
        r.foundGrasps[0].X_WG.translation().z() = kNaN;
        EXPECT_ERROR_MATCHES(writeHtmlReport(r, out), "PlanRecord.foundGrasps\\[0\\].X_WG: pose must be finite");
    }
    std::ifstream never(out);
    EXPECT_FALSE(never.good()) << "no file is written for a bad record";
}
