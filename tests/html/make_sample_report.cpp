/* Writes the synthetic plan report page used by check_html_chromium.sh:
   html_report_sample OUT.html [full|static|failed|empty]
   full (default): tests/html/sample_record.h; static: failed run without trajectory, robot drawn at one pose,
   no grasp; failed: the same with two found grasps drawn as hands; empty: nothing to draw. */
#include <exception>
#include <iostream>
#include <string>

#include "../../examples/tools/HtmlReport.h"
#include "sample_record.h"

int main(int argc, char **argv)
{
    const std::string variant = argc == 3 ? argv[2] : "full";
    if ((argc != 2 && argc != 3) || (variant != "full" && variant != "static" && variant != "failed" &&
                                       variant != "empty"))
    {
        std::cerr << "usage: " << argv[0] << " OUT.html [full|static|failed|empty]\n";
        return 2;
    }
    try
    {
        ompl_grasp::tools::PlanRecord record = ompl_grasp_test::sampleRecord();
        if (variant != "full")
        {
            record.success = false;
            record.reason = "no grasp found within the time limit";
            record.trajectory = ompl_grasp::Trajectory();
            record.grasp = ompl_grasp::GraspResult();
            for (auto &link : record.links)
                link.X_WS.resize(1);
        }
        if (variant == "failed")
            record.foundGrasps = ompl_grasp_test::sampleFoundGrasps(record);
        if (variant == "empty")
        {
            record.objects.clear();
            record.links.clear();
            record.treePoints.clear();
        }
        ompl_grasp::tools::writeHtmlReport(record, argv[1]);
    }
    catch (const std::exception &e)
    {
        std::cerr << argv[0] << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
