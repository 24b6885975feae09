// In the ParaView GUI, a Metropolis Point Sampler's density follows the opacity function
// the Color Map Editor edits for its Scalars array, as the Volume representation's does,
// and an edit there waits for Apply (or ParaView's auto-apply) instead of re-sampling on
// every drag: the sampler reads a copy of the function, which Apply brings up to date.
// Started with the plugin (paraview_plugin_add_auto_start).
#ifndef pqMetropolisOpacityBehavior_h
#define pqMetropolisOpacityBehavior_h

#include <QMap>
#include <QObject>
#include <QPair>
#include <QPointer>
#include <QSet>

#include <string>

class pqPipelineSource;
class pqRepresentation;
class pqView;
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
  void representationAdded(pqRepresentation* representation);
  void representationRemoved(pqRepresentation* representation);
  void legendInputChanged(vtkObject* property, unsigned long, void* clientData);

private:
  struct Follower
  {
    QPointer<pqPipelineSource> Source;
    vtkSMProxy* Opacity = nullptr; ///< the Color Map Editor's function followed
    vtkSMProxy* Copy = nullptr;    ///< the sampler's TransferFunction
    bool Pending = false;          ///< the editor's function changed since the last Apply
    bool Colored = false;          ///< its displays were coloured by Scalars (first Apply)
  };
  /// Follow (or stop following) as FollowColorMapOpacity and Scalars say; rescale: the
  /// array's colour map and opacity function take (or grow to) the input's range.
  void relink(Follower& follower, bool rescale);
  /// The sampler's own registered copy of the followed function, as its TransferFunction.
  void makeCopy(Follower& follower);
  /// The Properties panels made to know source (so that their Apply covers it).
  static void showToPanels(pqPipelineSource* source);
  /// After a state is loaded: Apply needed where the editor's curve is not the one sampled.
  static void markIfStale(Follower& follower);
  /// Whether function is the copy this behavior made for source (in this session or in
  /// the one that saved the state).
  static bool isCopyOf(vtkSMProxy* function, pqPipelineSource* source);
  static std::string copyName(pqPipelineSource* source);
  /// The annotation that marks a copy (kept in state files).
  static const char* const CopyAnnotation;
  /// The copy brought up to date with the followed function.
  static void copyPoints(Follower& follower);
  /// The points' displays coloured by the Scalars array, its legend shown.
  void colorByScalars(pqPipelineSource* source);

  /// The accumulator's image shown as the paper's (grey Intensity, or its RGB colours).
  static void showImage(pqPipelineSource* source);

  /// The legends of the view's colour maps as its Metropolis Images show them: none for
  /// a map only grey pictures use (X-ray, or Use Point Colors off).
  void updateLegends(pqView* view);
  /// Whether a display is a Metropolis Image drawn in grey.
  static bool showsGrey(vtkSMProxy* display);

  QMap<pqPipelineSource*, Follower> Followers;
  QSet<QPair<vtkSMProxy*, vtkSMProxy*>> HiddenLegends; ///< (colour map, view) hidden here
  QSet<pqView*> LegendUpdates;                          ///< views with an update queued
  QSet<pqPipelineSource*> Images; ///< the Particle Image Accumulators
  vtkEventQtSlotConnect* Connections;
};

#endif
