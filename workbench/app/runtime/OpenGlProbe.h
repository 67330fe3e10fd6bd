#pragma once
// What kind of OpenGL the interactive 3D views get. Under a software rasteriser (Mesa's
// llvmpipe, e.g. on Xvfb or a remote desktop) VTK's default 8x multisampling makes every render
// of a full cloud several times slower, so the live views turn it off there; exported figures
// are rendered separately and keep it.

#include <QSize>

class QVTKOpenGLNativeWidget;
class QWidget;
class vtkGenericOpenGLRenderWindow;
class vtkRenderer;

namespace segue::app {

// True when the default OpenGL context is a software renderer (llvmpipe, softpipe, swrast).
// Probed once, on the GUI thread, with a throwaway offscreen context.
bool isSoftwareOpenGl();

// A live 3D view of a scene: the widget (child of `parent`) shows `window`, which renders
// `renderer` on the scene background, without multisampling under software OpenGL. The mouse
// turns, pans and zooms the camera; VTK's own keys (stereo, wireframe, quit) are off.
QVTKOpenGLNativeWidget* makeLiveSceneWidget(QWidget* parent, vtkGenericOpenGLRenderWindow& window,
                                            vtkRenderer& renderer, QSize minimumSize);

}  // namespace segue::app
