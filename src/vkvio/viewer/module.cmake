# The WebSocket transport is websocketpp 0.8, whose headers do not compile as C++20 (template-id
# constructors): that one file is C++17 and its header uses only the standard library, so the rest
# of the module stays C++20. The include directories are private, so the installed package needs
# neither library.
set(vkvio_transport_source ${CMAKE_CURRENT_SOURCE_DIR}/vkvio/viewer/websocket_transport.cpp)
set(vkvio_transport_options -std=c++17)
if("thread" IN_LIST VKVIO_SANITIZE)
  # asio's handler fences: g++ warns that TSan does not model atomic_thread_fence (-Wtsan);
  # asio's scheduler synchronises handlers through its mutex as well.
  list(APPEND vkvio_transport_options -Wno-tsan)
endif()
set_source_files_properties(${vkvio_transport_source} PROPERTIES COMPILE_OPTIONS "${vkvio_transport_options}"
                            COMPILE_DEFINITIONS ASIO_STANDALONE)
target_include_directories(${vkvio_module_target} SYSTEM PRIVATE ${VKVIO_WEBSOCKETPP_INCLUDE_DIR} ${VKVIO_ASIO_INCLUDE_DIR})
# The web page's folder when neither $VKVIO_WEB_DIR nor an installed share/vkvio/web/viewer is there.
target_compile_definitions(${vkvio_module_target} PRIVATE VKVIO_REPO_WEB_DIR="${PROJECT_SOURCE_DIR}/web/viewer")
