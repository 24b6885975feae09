// In the ParaView GUI, a Metropolis Point Sampler's density follows the opacity function
// the Color Map Editor edits for its Scalars array, as the Volume representation's does,
// and an edit there waits for Apply (or ParaView's auto-apply) instead of re-sampling on
// every drag: the sampler reads a copy of the function, which Apply brings up to date.
// Started with the plugin (paraview_plugin_add_auto_start).
#ifndef pqMetropolisOpacityBehavior_h
#define pqMetropolisOpacityBehavior_h

#include <QMap>
#include <QObject>
#include <QPointer>
#include <QSet>

class pqPipelineSource;
class pqServerManagerModelItem;
class vtkEventQtSlotConnect;
class vtkObject;
class vtkSMProxy;

class pqMetropolisOpacityBehavior : public QObject
{
  Q_OBJECT

public:
  explicit pqMetropolisOpacityBehavior(QObject* parent = nullptr);
  ~pqMetropolisOpacityBehavior() override;
  void startup();
  void shutdown();

private Q_SLOTS:
  void sourceAdded(pqPipelineSource* source);
  void sourceRemoved(pqPipelineSource* source);
  void modifiedStateChanged(pqServerManagerModelItem* item);
  void linkChanged(vtkObject* property, unsigned long, void* clientData);
  void opacityEdited(vtkObject* property, unsigned long, void* clientData);

private:
  struct Follower
  {
    QPointer<pqPipelineSource> Source;
    vtkSMProxy* Opacity = nullptr; ///< the Color Map Editor's function followed
    vtkSMProxy* Copy = nullptr;    ///< the sampler's TransferFunction
    bool Pending = false;          ///< the editor's function changed since the last Apply
    bool Colored = false;          ///< its displays were coloured by Scalars (first Apply)
  };
  /// Follow (or stop following) as FollowColorMapOpacity and Scalars say.
  void relink(Follower& follower);
  /// The copy brought up to date with the followed function.
  static void copyPoints(Follower& follower);
  /// The points' displays coloured by the Scalars array, its legend shown.
  void colorByScalars(pqPipelineSource* source);

  /// The accumulator's image shown as the paper's (grey Intensity, or its RGB colours).
  static void showImage(pqPipelineSource* source);

  QMap<pqPipelineSource*, Follower> Followers;
  QSet<pqPipelineSource*> Images; ///< the Particle Image Accumulators
  vtkEventQtSlotConnect* Connections;
};

#endif
