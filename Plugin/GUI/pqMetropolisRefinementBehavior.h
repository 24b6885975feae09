// In the ParaView GUI, a Metropolis Image whose picture refines (EmissionAbsorption with
// Refinement Steps > 1) is rendered again after each render until its last step is in, as
// a script would call Render() again: the view keeps improving without the user clicking,
// and stops when the picture is whole (or as soon as the camera moves: the representation
// starts again from step 1 then). It also turns on the sampler's preview for every sampler
// created in the GUI (PreviewPoints, one million points: a large image volume's first
// picture in about a second) and, once a view has drawn a preview, asks the sampler for the
// full run (RefinePreview) and renders again. Started with the plugin
// (paraview_plugin_add_auto_start).
#ifndef pqMetropolisRefinementBehavior_h
#define pqMetropolisRefinementBehavior_h

#include <QObject>

class pqPipelineSource;
class pqView;

class pqMetropolisRefinementBehavior : public QObject
{
  Q_OBJECT

public:
  explicit pqMetropolisRefinementBehavior(QObject* parent = nullptr);
  ~pqMetropolisRefinementBehavior() override;
  void startup();
  void shutdown();

private Q_SLOTS:
  void viewAdded(pqView* view);
  void sourceAdded(pqPipelineSource* source);
  void rendered();
};

#endif
