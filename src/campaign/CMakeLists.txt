# vpcampaign: campaigns (spec, isolated runs, durable records, merge) and the
# reports drawn from their records. Runs execute `vpbench solve` in child
# processes; the solver registry is linked only to validate campaign files.
add_library(vpcampaign STATIC campaign.cpp records.cpp runner.cpp outcome.cpp jobs.cpp reference.cpp ../report/report.cpp ../report/plots.cpp ../report/export.cpp ../report/tables.cpp)
target_include_directories(vpcampaign PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(vpcampaign PUBLIC vptours vpsolvers vpvisibility PRIVATE SQLite::SQLite3)
target_compile_options(vpcampaign PRIVATE ${VPBENCH_WARNINGS})
