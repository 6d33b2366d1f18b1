# Self-contained HTML plan report (examples/tools/HtmlReport.cpp): unit tests, and a check of the page in
# headless Chromium (skipped, exit code 77, where chromium or python3 is missing).
# With the examples' tools library both programs link its HtmlReport.o: one compile of HtmlReport.cpp instead of
# three (15 s of CPU each); without the examples they compile the source themselves.
if(TARGET ompl_grasp_tools)
  set(OMPL_GRASP_HTML_REPORT_SOURCE "")
  set(OMPL_GRASP_HTML_REPORT_LIBRARY ompl_grasp_tools)
else()
  set(OMPL_GRASP_HTML_REPORT_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/tools/HtmlReport.cpp)
  set(OMPL_GRASP_HTML_REPORT_LIBRARY "")
endif()

ompl_grasp_add_test(test_html_report test_html_report.cpp ${OMPL_GRASP_HTML_REPORT_SOURCE})
target_link_libraries(test_html_report PRIVATE ${OMPL_GRASP_HTML_REPORT_LIBRARY})

# Writes the synthetic report page (tests/html/sample_record.h) the Chromium check renders.
add_executable(html_report_sample make_sample_report.cpp ${OMPL_GRASP_HTML_REPORT_SOURCE})
target_link_libraries(html_report_sample PRIVATE ompl_grasp::ompl_grasp ${OMPL_GRASP_HTML_REPORT_LIBRARY})
target_compile_options(html_report_sample PRIVATE -Wall -Wextra)
target_precompile_headers(html_report_sample REUSE_FROM ompl_grasp_program_pch)

add_test(NAME html_report_chromium
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_html_chromium.sh
    $<TARGET_FILE:html_report_sample> ${CMAKE_CURRENT_BINARY_DIR}/chromium_check)
set_tests_properties(html_report_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The page of a failed plan (robot at its start, found grasps, target marker) also renders without errors.
add_test(NAME html_report_chromium_failed
  COMMAND bash -c "$<TARGET_FILE:html_report_sample> ${CMAKE_CURRENT_BINARY_DIR}/failed.html failed && bash ${CMAKE_CURRENT_SOURCE_DIR}/check_html_chromium.sh --page ${CMAKE_CURRENT_BINARY_DIR}/failed.html ${CMAKE_CURRENT_BINARY_DIR}/chromium_check_failed")
set_tests_properties(html_report_chromium_failed PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
