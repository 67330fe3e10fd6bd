// Following a moving person: the camera moves with them across the floor, not up and down, and
// keepInView() widens the view just enough to hold the whole body, never narrowing it.
#include "segue/render/CameraFollow.h"

#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkNew.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

namespace segue::render {
namespace {

Eigen::AlignedBox3f personAt(float x, float y = 0.0F, float height = 1.8F) {
  return {Eigen::Vector3f(x - 0.3F, y - 0.5F * height, 2.3F),
          Eigen::Vector3f(x + 0.3F, y + 0.5F * height, 2.7F)};
}

struct View {
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  View() {
    window->SetOffScreenRendering(1);
    window->SetSize(400, 300);
    window->AddRenderer(renderer);
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->SetPosition(0.0, 0.0, 0.0);
    camera->SetFocalPoint(0.0, 0.0, 2.5);
    camera->SetViewUp(0.0, -1.0, 0.0);
    camera->SetViewAngle(30.0);
  }
  Eigen::Vector3d focal() const {
    double f[3];
    renderer->GetActiveCamera()->GetFocalPoint(f);
    return {f[0], f[1], f[2]};
  }
};

TEST(CameraFollow, MovesWithThePersonAcrossTheFloorButNotUpAndDown) {
  View view;
  CameraFollow follow;
  follow.follow(*view.renderer, personAt(0.0F).center());  // only recorded
  EXPECT_NEAR(view.focal().x(), 0.0, 1e-9);
  const double angle = view.renderer->GetActiveCamera()->GetViewAngle();
  for (int step = 1; step <= 30; ++step) {
    // 1.5 m to the right while jumping 0.3 m up and down.
    const float x = 0.05F * static_cast<float>(step);
    const float y = step % 2 == 0 ? -0.3F : 0.0F;
    follow.follow(*view.renderer, personAt(x, y).center());
    EXPECT_NEAR(view.focal().x(), x, 0.006) << "step " << step;
    EXPECT_NEAR(view.focal().y(), 0.0, 1e-9) << "step " << step;
  }
  EXPECT_DOUBLE_EQ(view.renderer->GetActiveCamera()->GetViewAngle(), angle) << "zoom kept";
  // A jitter under 5 mm leaves the camera where it is.
  const Eigen::Vector3d before = view.focal();
  follow.follow(*view.renderer, personAt(1.503F).center());
  EXPECT_EQ(view.focal(), before);
}

TEST(CameraFollow, KeepInViewWidensUntilTheWholeBodyFitsAndNeverNarrows) {
  View view;
  view.renderer->GetActiveCamera()->SetViewAngle(10.0);  // zoomed in on the chest
  const Eigen::AlignedBox3f person = personAt(0.0F);
  ASSERT_GT(viewExtent(*view.renderer, person), 1.0);  // the head and feet are out of the frame
  keepInView(*view.renderer, person);
  const double extent = viewExtent(*view.renderer, person);
  EXPECT_LE(extent, 0.9 + 1e-3);
  EXPECT_GT(extent, 0.8) << "widened no more than needed";
  const double angle = view.renderer->GetActiveCamera()->GetViewAngle();
  keepInView(*view.renderer, personAt(0.0F, 0.0F, 0.5F));  // a small box: no zoom in
  EXPECT_DOUBLE_EQ(view.renderer->GetActiveCamera()->GetViewAngle(), angle);
}

}  // namespace
}  // namespace segue::render
