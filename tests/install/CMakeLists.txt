# The installed package, used from outside the tree.
add_test(NAME install.find_package_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 300)
