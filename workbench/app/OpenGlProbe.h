#pragma once
// What kind of OpenGL the interactive 3D views get. Under a software rasteriser (Mesa's
// llvmpipe, e.g. on Xvfb or a remote desktop) VTK's default 8x multisampling makes every render
// of a full cloud several times slower, so the live views turn it off there; exported figures
// are rendered separately and keep it.

namespace segue::app {

// True when the default OpenGL context is a software renderer (llvmpipe, softpipe, swrast).
// Probed once, on the GUI thread, with a throwaway offscreen context.
bool isSoftwareOpenGl();

}  // namespace segue::app
