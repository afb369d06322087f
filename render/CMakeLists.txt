# Offscreen renderer: plain Frame data -> pixels -> PNG / video. Never sees the engine.
file(GLOB render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(furrow_render STATIC ${render_sources})
target_include_directories(furrow_render PUBLIC ${PROJECT_SOURCE_DIR})
# Only libOSMesa: linking libGL too sends every GL call to glvnd, and nothing renders
# (render/README.md, "Platform notes").
# nlohmann_json: the Frame <-> JSON reader/writer (frame_json.h).
# Threads: FrameSink writes frames on a background thread.
find_package(Threads REQUIRED)
target_link_libraries(furrow_render PUBLIC PkgConfig::OSMESA PNG::PNG Freetype::Freetype
    Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(furrow_render PRIVATE GL_GLEXT_PROTOTYPES=1
    FURROW_FONT_PATH="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
