/* Writes the synthetic plan report page used by check_html_chromium.sh: make_sample_report OUT.html */
#include <exception>
#include <iostream>

#include "../../examples/tools/HtmlReport.h"
#include "sample_record.h"

int main(int argc, char **argv)
{
    if (argc != 2)
    {
        std::cerr << "usage: " << argv[0] << " OUT.html\n";
        return 2;
    }
    try
    {
        ompl_grasp::tools::writeHtmlReport(ompl_grasp_test::sampleRecord(), argv[1]);
    }
    catch (const std::exception &e)
    {
        std::cerr << argv[0] << ": " << e.what() << "\n";
        return 1;
    }
    return 0;
}
