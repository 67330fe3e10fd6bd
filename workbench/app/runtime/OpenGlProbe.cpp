#include "runtime/OpenGlProbe.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QString>

#include "segue/render/CaptureScene.h"

namespace segue::app {

namespace {

// Mouse rotation, pan and zoom as VTK's trackball camera, without VTK's own keys: they turned on
// red/blue stereo ("3"), wireframe ("w"), picking ("p") and even quit the program ("e", "q")
// while the workbench's keys (frames, playback) were meant.
class SceneInteractorStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static SceneInteractorStyle* New();
  vtkTypeMacro(SceneInteractorStyle, vtkInteractorStyleTrackballCamera)
  void OnChar() override {}
  void OnKeyPress() override {}
  void OnKeyRelease() override {}
};
vtkStandardNewMacro(SceneInteractorStyle)

}  // namespace

bool isSoftwareOpenGl() {
  static const bool software = [] {
    QOffscreenSurface surface;
    surface.create();
    QOpenGLContext context;
    if (!context.create() || !context.makeCurrent(&surface)) return false;
    const auto* renderer =
        reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
    const QString name = QString::fromLatin1(renderer != nullptr ? renderer : "").toLower();
    context.doneCurrent();
    return name.contains(QStringLiteral("llvmpipe")) || name.contains(QStringLiteral("softpipe")) ||
           name.contains(QStringLiteral("swrast")) || name.contains(QStringLiteral("software"));
  }();
  return software;
}

QVTKOpenGLNativeWidget* makeLiveSceneWidget(QWidget* parent, vtkGenericOpenGLRenderWindow& window,
                                            vtkRenderer& renderer, QSize minimumSize) {
  auto* widget = new QVTKOpenGLNativeWidget(parent);
  widget->setMinimumSize(minimumSize);
  widget->setRenderWindow(&window);
  if (isSoftwareOpenGl()) window.SetMultiSamples(0);
  window.AddRenderer(&renderer);
  render::applySceneBackground(renderer);
  if (vtkRenderWindowInteractor* interactor = widget->interactor()) {
    vtkNew<SceneInteractorStyle> style;
    interactor->SetInteractorStyle(style);
  }
  return widget;
}

}  // namespace segue::app
