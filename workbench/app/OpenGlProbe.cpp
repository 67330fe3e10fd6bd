#include "OpenGlProbe.h"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QString>

namespace segue::app {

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

}  // namespace segue::app
