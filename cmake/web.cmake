# The viewer's page (web/): npm installs the pinned packages of
# web/package-lock.json, esbuild bundles the page into
# $<TARGET_FILE_DIR:hquad_cli>/web (build/web: index.html, app.js, app.css),
# where `hquad serve` finds it; `cmake --install` puts it in share/hquad/web.
#
# `npm ci` runs only when web/node_modules is missing or the lock file is newer
# than npm's record of the last install (node_modules/.package-lock.json), so
# a rebuild with the packages in place needs no network. PUPPETEER_SKIP_DOWNLOAD:
# the browser test drives Debian's chromium, never a downloaded browser.
set(_web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(_web_out ${CMAKE_BINARY_DIR}/web)
set(_web_installed ${_web_src}/node_modules/.package-lock.json)

add_custom_command(
  OUTPUT ${_web_installed}
  COMMAND ${CMAKE_COMMAND} -E env PUPPETEER_SKIP_DOWNLOAD=1 PUPPETEER_SKIP_CHROMIUM_DOWNLOAD=1
          ${HQUAD_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${_web_installed}
  DEPENDS ${_web_src}/package.json ${_web_src}/package-lock.json
  WORKING_DIRECTORY ${_web_src}
  COMMENT "npm ci in web/ (the viewer's packages, pinned by package-lock.json)"
  VERBATIM)

file(GLOB _web_sources CONFIGURE_DEPENDS ${_web_src}/src/*.js)
add_custom_command(
  OUTPUT ${_web_out}/index.html ${_web_out}/app.js ${_web_out}/app.css
  COMMAND ${HQUAD_NODE} ${_web_src}/build.mjs ${_web_out}
  DEPENDS ${_web_installed} ${_web_src}/build.mjs ${_web_src}/index.html ${_web_src}/app.css ${_web_sources}
  WORKING_DIRECTORY ${_web_src}
  COMMENT "esbuild: the viewer's page into ${_web_out}"
  VERBATIM)

add_custom_target(hquad_web ALL DEPENDS ${_web_out}/index.html ${_web_out}/app.js ${_web_out}/app.css)
add_dependencies(hquad_cli hquad_web)
install(FILES ${_web_out}/index.html ${_web_out}/app.js ${_web_out}/app.css ${_web_out}/app.js.map
        DESTINATION share/hquad/web)
