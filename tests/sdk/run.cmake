# The SDK as a third party gets it (zxing-cpp's test/install/run.cmake): install this build
# into a scratch prefix, configure and build sdk/examples/hello_plugin against it in a separate
# tree with CMAKE_PREFIX_PATH, render it with the INSTALLED atoll, run its own tests (the
# installed test host), install it into the prefix and render it again with no search path.
# Then sdk/examples/markers, the entity example: its scene's three markers are in the image,
# and one fewer after --remove; alone in the installed test host with an entity added and edited
# from its command line. Then sdk/examples/lit_torus against its golden.
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DPYTHON=python3 [-DGENERATOR=Ninja] [-DSTATIC=ON] -P run.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR PYTHON)
  if(NOT ${var})
    message(FATAL_ERROR "run.cmake: -D${var}=... is required")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
set(consumer ${WORK_DIR}/hello-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "SDK install test: ${what} failed (${rc}):\n  ${ARGN}\n${out}")
  endif()
  message(STATUS "ok: ${what}")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install into ${prefix}" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# The layout the installed host and the package promise. Build-tree resource folders are
# symlinks into the sources; the prefix must hold real files.
file(GLOB_RECURSE cmake_dirs LIST_DIRECTORIES true ${prefix}/*/cmake/Atoll)
list(FILTER cmake_dirs INCLUDE REGEX "/cmake/Atoll$")
if(NOT cmake_dirs)
  message(FATAL_ERROR "SDK install test: no <libdir>/cmake/Atoll under ${prefix}")
endif()
list(GET cmake_dirs 0 cmake_dir)
get_filename_component(libdir ${cmake_dir}/../.. ABSOLUTE)
set(expected
  bin/atoll bin/atoll-test-host include/atoll/plugin.h include/atoll/plugin.hpp include/atoll/testhost.hpp
  include/atoll/glad/glad/gl.h include/atoll/glad/KHR/khrplatform.h share/atoll/shaders/atoll/common.glsl
  ${libdir}/atoll/plugins/org.atoll.sky/shaders/sky.frag ${libdir}/atoll/plugins/org.atoll.sky/stress.json
  ${libdir}/atoll/plugins/org.atoll.terrain/shaders/terrain.vert
  ${libdir}/atoll/plugins/org.atoll.terrain/assets/island.png
  ${cmake_dir}/AtollConfig.cmake ${cmake_dir}/AtollConfigVersion.cmake ${cmake_dir}/AtollTargets.cmake
  ${cmake_dir}/AtollPluginTargets.cmake)
if(NOT STATIC)
  list(APPEND expected ${libdir}/atoll/plugins/org.atoll.sky.so ${libdir}/atoll/plugins/org.atoll.terrain.so)
endif()
foreach(f IN LISTS expected)
  if(NOT IS_ABSOLUTE ${f})
    set(f ${prefix}/${f})
  endif()
  if(NOT EXISTS ${f})
    message(FATAL_ERROR "SDK install test: ${f} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE links LIST_DIRECTORIES true ${prefix}/*)
foreach(f IN LISTS links)
  if(IS_SYMLINK ${f} AND NOT f MATCHES "\\.so(\\.[0-9]+)*$")
    message(FATAL_ERROR "SDK install test: ${f} is a symlink; the prefix must hold copies "
                        "(install(DIRECTORY <dir>/ ...) of the source folder, not of the build-tree link)")
  endif()
endforeach()
message(STATUS "ok: layout (${libdir})")

set(generator)
if(GENERATOR)
  set(generator -G ${GENERATOR})
endif()
run("configure hello_plugin against the prefix" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/sdk/examples/hello_plugin
    -B ${consumer} ${generator} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run("build hello_plugin" ${CMAKE_COMMAND} --build ${consumer})

set(scene ${SOURCE_DIR}/sdk/examples/hello_plugin/scenes/hello.json)
run("render hello with the installed atoll (--plugin-dir)"
    ${prefix}/bin/atoll render ${scene} -o ${WORK_DIR}/hello.png --plugin-dir ${consumer}/atoll-plugins)
run("hello's tests with the installed test host" ${CMAKE_CTEST_COMMAND} --test-dir ${consumer} --output-on-failure)

# Installed beside the host, the plugin is found with no search path at all.
run("install hello into the prefix" ${CMAKE_COMMAND} --install ${consumer} --prefix ${prefix})
run("render hello from the prefix" ${CMAKE_COMMAND} -E env --unset=ATOLL_PLUGIN_PATH
    ${prefix}/bin/atoll render ${scene} -o ${WORK_DIR}/hello-installed.png)
file(SHA256 ${WORK_DIR}/hello.png a)
file(SHA256 ${WORK_DIR}/hello-installed.png b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "SDK install test: hello.png and hello-installed.png differ: the same plugin "
                      "rendered differently from the build tree and from the prefix")
endif()
if(NOT STATIC)
  run("installed sky's stress cases in the installed test host"
      ${prefix}/bin/atoll-test-host ${libdir}/atoll/plugins/org.atoll.sky.so --stress all)
endif()

# Entities: the scene's markers, red (top left), green (centre), blue (bottom right) on black,
# each 20 pixels wide in a 160x90 image; pixels.py counts rows from the top, as the scene's y
# does. The red square covers columns 30..49 and rows 12..31: its edges pin the convention.
set(markers ${WORK_DIR}/markers-build)
run("configure markers against the prefix" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/sdk/examples/markers
    -B ${markers} ${generator} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run("build markers" ${CMAKE_COMMAND} --build ${markers})
set(render_markers ${prefix}/bin/atoll render ${SOURCE_DIR}/sdk/examples/markers/scenes/markers.json
    --plugin-dir ${markers}/atoll-plugins)
set(pixels ${PYTHON} ${CMAKE_CURRENT_LIST_DIR}/pixels.py)
run("render three markers" ${render_markers} -o ${WORK_DIR}/markers.png)
run("three markers in markers.png" ${pixels} ${WORK_DIR}/markers.png
    40,22=255,0,0 80,45=0,255,0 120,67=0,0,255 10,80=0,0,0
    30,22=255,0,0 50,22=0,0,0 40,12=255,0,0 40,11=0,0,0)
run("render with --remove 'com.example.markers.marker[green]'" ${render_markers} -o ${WORK_DIR}/markers-removed.png
    --remove "com.example.markers.marker[green]")
run("two markers in markers-removed.png" ${pixels} ${WORK_DIR}/markers-removed.png
    40,22=255,0,0 80,45=0,0,0 120,67=0,0,255)
# The same plugin alone in the installed test host, its entities given on the command line:
# a red marker near the top left, then moved to the bottom right and recoloured.
set(test_markers ${prefix}/bin/atoll-test-host ${markers}/atoll-plugins/com.example.markers.so --size 160x90
    --add "marker[a]" --set "marker[a].x=0.25" --set "marker[a].y=0.25" --set "marker[a].size=20"
    --set "marker[a].color=1,0,0")
run("one marker added in the test host" ${test_markers} -o ${WORK_DIR}/markers-testhost.png)
run("the added marker in markers-testhost.png" ${pixels} ${WORK_DIR}/markers-testhost.png
    40,22=255,0,0 120,67=0,0,0 40,11=0,0,0)
run("the marker moved and recoloured in the test host" ${test_markers} --set "marker[a].x=0.75"
    --set "marker[a].y=0.75" --set "marker[a].color=0,0,1" -o ${WORK_DIR}/markers-testhost-moved.png)
run("the moved marker in markers-testhost-moved.png" ${pixels} ${WORK_DIR}/markers-testhost-moved.png
    40,22=0,0,0 120,67=0,0,255)
# Lit geometry from outside the tree: sdk/examples/lit_torus is lit and shadowed by the
# installed lighting plugin, casts onto the installed primitives plugin's plane and receives the
# box's shadow. Its golden must match, and each mutation (a shadow or a light lost, a coarser
# map, the geometry moved) must fail the same comparison.
set(torus ${WORK_DIR}/torus-build)
run("configure lit_torus against the prefix" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/sdk/examples/lit_torus
    -B ${torus} ${generator} -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run("build lit_torus" ${CMAKE_COMMAND} --build ${torus})
set(render_torus ${CMAKE_COMMAND} -E env --unset=ATOLL_PLUGIN_PATH ${prefix}/bin/atoll render
    ${SOURCE_DIR}/sdk/examples/lit_torus/scenes/lit_torus.json --plugin-dir ${torus}/atoll-plugins)
set(golden ${SOURCE_DIR}/sdk/examples/lit_torus/golden/lit_torus.png)
set(compare ${prefix}/bin/atoll compare --max 10 --mean 0.05)
run("render lit_torus with the installed host and plugins" ${render_torus} -o ${WORK_DIR}/lit_torus.png)
run("lit_torus.png matches its golden" ${compare} ${WORK_DIR}/lit_torus.png ${golden}
    --diff ${WORK_DIR}/lit_torus.diff.png)
foreach(mutation "--set;com.example.torus.casts_shadows=false" "--set;lighting.pcf_radius=0"
                 "--set;lighting.shadow_map_size=512" "--set;lighting.spot_light[lamp].shadows=false"
                 "--remove;primitives.box[block]" "--set;com.example.torus.tilt_degrees=62"
                 "--set;com.example.torus.brdf=true")
  run("render lit_torus with ${mutation}" ${render_torus} -o ${WORK_DIR}/lit_torus_mutated.png ${mutation})
  execute_process(COMMAND ${compare} ${WORK_DIR}/lit_torus_mutated.png ${golden} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 1)
    message(FATAL_ERROR "SDK install test: lit_torus with ${mutation} still matches its golden (${rc}): ${out}")
  endif()
  message(STATUS "ok: lit_torus with ${mutation} fails its golden")
endforeach()
message(STATUS "SDK install test passed")
