# One static library per layer (docs/architecture.md, "Boundaries"). Each
# links only the layers it may use, and the linker holds it to that:
# cotransport_layer() links every object of the layer into a throwaway
# shared library with --no-undefined, so a layer that calls into a layer it
# does not link (render or site calling the simulation, say) fails to build.
# Headers of a dependency it does not link are not on its include path
# (Bullet's are private to physics/), so including them fails too.

function(cotransport_layer target)
  set(check ${target}_link_check)
  add_library(${check} SHARED ${PROJECT_SOURCE_DIR}/cmake/layer_link_check.cpp)
  target_link_libraries(${check} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,${target}>")
  target_link_options(${check} PRIVATE LINKER:--no-undefined)
  set_target_properties(${check} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/layer_link_checks)
  set_property(GLOBAL APPEND PROPERTY COTRANSPORT_LAYERS ${target})
endfunction()

# Everything `target` links, directly or through other targets, one name a
# line (imported targets by name and by the files they stand for).
function(_cotransport_link_closure target out_var)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue item)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    string(REGEX REPLACE "^\\$<LINK_LIBRARY:[A-Z_]+,(.*)>$" "\\1" item "${item}")
    if(item STREQUAL "" OR item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    if(TARGET ${item})
      get_target_property(aliased ${item} ALIASED_TARGET)
      if(aliased)
        list(APPEND queue ${aliased})
        continue()
      endif()
      get_target_property(imported ${item} IMPORTED)
      if(NOT imported)
        get_target_property(direct ${item} LINK_LIBRARIES)
        if(direct)
          list(APPEND queue ${direct})
        endif()
      endif()
      get_target_property(interface ${item} INTERFACE_LINK_LIBRARIES)
      if(interface)
        list(APPEND queue ${interface})
      endif()
    endif()
  endwhile()
  list(REMOVE_ITEM seen ${target})
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

# ${PROJECT_BINARY_DIR}/layer_links/<layer>.txt for every layer.
function(cotransport_write_layer_links)
  get_property(layers GLOBAL PROPERTY COTRANSPORT_LAYERS)
  foreach(layer IN LISTS layers)
    _cotransport_link_closure(${layer} closure)
    list(JOIN closure "\n" text)
    file(WRITE ${PROJECT_BINARY_DIR}/layer_links/${layer}.txt "${text}\n")
  endforeach()
endfunction()
