; Streams of the CoCo-TAMP fetch domain (paper Appendix D). Implemented in C++ in
; modules/planner/src/planner.cpp; the paper's keywords (:inp :dom :out :cert) and the
; PDDLStream ones (:inputs :domain :outputs :certified) are both accepted.
(define (stream coco-fetch)
  ; Belief poses of ?o on ?s: the particles of the (object, surface) filter, heaviest first.
  (:stream sample-PoseB
    :inp (?o ?s)
    :dom (and (IsItem ?o) (IsSurf ?s) (Searchable ?o ?s))
    :out (?pb)
    :cert (and (PoseB ?o ?pb ?s) (Pose ?o ?pb ?s)))

  ; A base pose 0.5-1.5 m from ?pb and head pan/tilt that see ?pb (frustum, unoccluded),
  ; collision-free.
  (:stream inverse-visibility
    :inp (?o ?pb ?s)
    :dom (and (IsItem ?o) (IsSurf ?s) (PoseB ?o ?pb ?s))
    :out (?hq ?ht ?bq)
    :cert (and (Vis ?o ?pb ?bq ?hq ?ht) (BConf ?bq)))

  (:stream sample-grasp
    :inputs (?o)
    :domain (IsItem ?o)
    :outputs (?g)
    :certified (Grasp ?o ?g))

  ; A base pose from which the simplified HSR arm reaches ?p with ?g.
  (:stream inverse-kinematics
    :inputs (?o ?p ?s ?g)
    :domain (and (Pose ?o ?p ?s) (Grasp ?o ?g))
    :outputs (?q)
    :certified (and (Kin ?o ?p ?s ?g ?q) (BConf ?q)))

  ; A point on the top face of the goal surface.
  (:stream sample-place-pose
    :inputs (?o ?s)
    :domain (and (IsItem ?o) (Placeable ?o ?s))
    :outputs (?p)
    :certified (Pose ?o ?p ?s))

  ; A collision-free SE(2) base path (straight line if free, else OMPL).
  (:stream plan-base-motion
    :inputs (?q1 ?q2)
    :domain (and (BConf ?q1) (BConf ?q2))
    :outputs (?t)
    :certified (BMotion ?q1 ?t ?q2)))
