# Deployment checks (deploy/): the fleet behind nginx, the runtime package list, the
# Kubernetes manifests and the systemd unit. Each takes the built binary's path.
find_program(PEM_DEPLOY_PYTHON3 python3 HINTS /usr/bin REQUIRED)
find_program(PEM_NGINX nginx HINTS /usr/sbin REQUIRED)
find_program(PEM_NODE node REQUIRED)
find_program(PEM_SYSTEMD_ANALYZE systemd-analyze REQUIRED)

add_test(NAME deploy.fleet_behind_nginx
         COMMAND ${PEM_DEPLOY_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_fleet.py $<TARGET_FILE:pemrender> ${PEM_NGINX})
add_test(NAME deploy.runtime_packages_cover_the_binary
         COMMAND ${PEM_DEPLOY_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_runtime_packages.py $<TARGET_FILE:pemrender>)
# The validator is installed by scripts/install-test-tools.sh (make test runs it).
add_test(NAME deploy.kubernetes_manifests_validate
         COMMAND ${PEM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_k8s.mjs ${PROJECT_SOURCE_DIR}/.tools/node_modules
                 ${PROJECT_SOURCE_DIR}/deploy/k8s)
add_test(NAME deploy.systemd_unit_verifies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_systemd_unit.sh $<TARGET_FILE:pemrender>)

set_tests_properties(deploy.fleet_behind_nginx PROPERTIES TIMEOUT 240
                     ${pem_test_preload}
                     # Four service processes at once: not beside the other heavy tests.
                     RUN_SERIAL TRUE)
set_tests_properties(deploy.runtime_packages_cover_the_binary deploy.kubernetes_manifests_validate
                     deploy.systemd_unit_verifies PROPERTIES TIMEOUT 120)
