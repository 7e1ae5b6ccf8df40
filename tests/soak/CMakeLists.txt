# A short soak (bench/soak/run_soak.py): 30 s of mixed valid and invalid load with wrk on
# loopback. Memory may grow by the cache budgets here, the caches still filling;
# docs/reliability.md has the 10-minute run, where the growth bound is tight.
find_program(PEM_SOAK_PYTHON3 python3 HINTS /usr/bin REQUIRED)
add_test(NAME soak.mixed_load_for_30s_gives_only_designed_refusals
         COMMAND ${PEM_SOAK_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/soak/run_soak.py
                 --pemrender $<TARGET_FILE:pemrender> --seconds 30 --connections 4 --max-growth-mib 200)
set_tests_properties(soak.mixed_load_for_30s_gives_only_designed_refusals PROPERTIES TIMEOUT 300 COST 30
                     ${pem_test_preload})
