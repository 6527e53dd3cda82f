# The layout of components/ (docs/architecture.md "Folders"), on the source tree; label layout.
add_test(NAME Layout.CoresApartFromNodesAndShortFunctions
         COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR} -p "layout_test.py" -v)
set_tests_properties(Layout.CoresApartFromNodesAndShortFunctions PROPERTIES LABELS layout TIMEOUT 60)
