# Installing (issue 15): an install into a temporary prefix run from an empty folder, the .deb's
# files and Depends, the man pages against --help, bash completion. Shell scripts as in cli/.
set(SNAKE_INSTALL_TESTS ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME "install: the installed console runs from an empty folder"
         COMMAND bash ${SNAKE_INSTALL_TESTS}/install.tests.sh ${PROJECT_BINARY_DIR} ${SNAKE_SOURCE_DIR}
                 ${PROJECT_VERSION})
add_test(NAME "install: the .deb's files and Depends"
         COMMAND bash ${SNAKE_INSTALL_TESTS}/deb.tests.sh ${PROJECT_BINARY_DIR} ${SNAKE_SOURCE_DIR}
                 ${PROJECT_VERSION})
add_test(NAME "install: the man pages match --help"
         COMMAND bash ${SNAKE_INSTALL_TESTS}/man.tests.sh $<TARGET_FILE:snake-console>
                 $<TARGET_FILE:snake-servo-sim> ${PROJECT_BINARY_DIR}/man)
add_test(NAME "install: bash completion"
         COMMAND bash ${SNAKE_INSTALL_TESTS}/completion.tests.sh $<TARGET_FILE:snake-console>
                 $<TARGET_FILE:snake-servo-sim> ${SNAKE_SOURCE_DIR}/dist/bash-completion/snake-console
                 ${SNAKE_SOURCE_DIR})
# The install and the package both write the build folder's install_manifest.txt (cmake's own
# record of an install): one at a time.
set_tests_properties("install: the installed console runs from an empty folder"
                     "install: the .deb's files and Depends" PROPERTIES RESOURCE_LOCK snake_install_manifest)

snake_isolate_tests()
