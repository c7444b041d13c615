# Deployment tests (docs/deploy.md, "Tests"). Label `container`: synergosd in its image under
# podman on loopback ports, the image built first by the `container_image` fixture (a cold build
# makes the base image with debootstrap, a few minutes; later runs reuse it). They skip (exit 77)
# when podman cannot run containers on the machine. Label `deploy`: checks of the deployment files
# that need no container.
set(_deploy_test ${CMAKE_CURRENT_SOURCE_DIR}/container_test.py)

add_test(NAME container_image COMMAND /usr/bin/python3 ${_deploy_test} image --build-dir ${PROJECT_BINARY_DIR})
set_tests_properties(container_image PROPERTIES LABELS container FIXTURES_SETUP synergos_image
                     SKIP_RETURN_CODE 77 TIMEOUT 1500 RESOURCE_LOCK synergos_podman)

foreach(_case server-suite python-client restart replicas kube-play execution)
  string(REPLACE "-" "_" _name "container_${_case}")
  add_test(NAME ${_name}
    COMMAND /usr/bin/python3 ${_deploy_test} ${_case} --build-dir ${PROJECT_BINARY_DIR}
            --server-test $<TARGET_FILE:server_test>)
  # One container test at a time: each starts servers that use both cores.
  set_tests_properties(${_name} PROPERTIES LABELS container FIXTURES_REQUIRED synergos_image
                       SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK synergos_podman)
endforeach()

add_test(NAME deploy_kubernetes_check COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_kubernetes_test.py)
set_tests_properties(deploy_kubernetes_check PROPERTIES LABELS deploy TIMEOUT 60)

add_test(NAME deploy_systemd_unit COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/systemd_test.py
                                          $<TARGET_FILE:synergosd>)
set_tests_properties(deploy_systemd_unit PROPERTIES LABELS deploy SKIP_RETURN_CODE 77 TIMEOUT 60)
