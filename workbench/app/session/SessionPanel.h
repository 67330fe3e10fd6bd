#pragma once
// The session's captures with what each holds (frames, rate, tracks, depth). Selecting one
// shows it in the main capture view; the context menu puts it in the second view.

#include <QWidget>

#include "session/SessionController.h"

class QLabel;
class QListWidget;

namespace segue::app {

class SessionPanel : public QWidget {
  Q_OBJECT

 public:
  explicit SessionPanel(SessionController& session, QWidget* parent = nullptr);
  QListWidget& list() { return *list_; }
  // The session's name and file name, as shown above the list.
  const QLabel& title() const { return *title_; }

 private:
  void rebuild();
  void showTitle();
  void showSelection(FrameRef ref);

  SessionController& session_;
  QLabel* title_ = nullptr;
  QListWidget* list_ = nullptr;
};

}  // namespace segue::app
