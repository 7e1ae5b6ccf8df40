# The malformed-input corpus (generate.py) through the command line and the service.
find_program(PEM_BAD_INPUT_PYTHON3 python3 HINTS /usr/bin REQUIRED)
set(pem_bad_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)

add_test(NAME bad_input.generate
         COMMAND ${PEM_BAD_INPUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/generate.py ${pem_bad_corpus})
set_tests_properties(bad_input.generate PROPERTIES FIXTURES_SETUP pem_bad_corpus)
add_test(NAME bad_input.service_refuses_each_with_a_4xx_and_stays_healthy
         COMMAND ${PEM_BAD_INPUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.py
                 --pemrender $<TARGET_FILE:pemrender> --corpus ${pem_bad_corpus} --skip-cli)
# Each command-line run opens the device (about a second on lavapipe): CI takes every
# eighth input, a share of every kind; docs/reliability.md has the full pass (--cli-every 1).
add_test(NAME bad_input.command_line_refuses_each_with_its_exit_code
         COMMAND ${PEM_BAD_INPUT_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_bad_inputs.py
                 --pemrender $<TARGET_FILE:pemrender> --corpus ${pem_bad_corpus} --skip-service --cli-every 8 --jobs 2)
set_tests_properties(bad_input.service_refuses_each_with_a_4xx_and_stays_healthy
                     bad_input.command_line_refuses_each_with_its_exit_code
                     PROPERTIES FIXTURES_REQUIRED pem_bad_corpus TIMEOUT 600 COST 30
                     ${pem_test_preload})
