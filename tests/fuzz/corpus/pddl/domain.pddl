; CoCo-TAMP fetch domain (paper Sec. II and Appendix D). Read by coco_planner
; (modules/planner); grammar and semantics in docs/planner.md.
;
; Continuous values are objects produced by the streams in stream.pddl: belief poses ?pb,
; place poses ?p, grasps ?g, base configurations ?q/?bq, head configurations ?hq, head
; trajectories ?ht and base trajectories ?t. The detect action is determinised: its effect
; is the most likely outcome (the object is at the sampled belief pose).
(define (domain coco-fetch)
  (:requirements :strips :negative-preconditions :action-costs)
  (:predicates
    (IsItem ?o) (IsSurf ?s) (IsRoom ?r) (InRoom ?s ?r)
    (Searchable ?o ?s)          ; bel(x_s = s) > 0 and ?o not yet found
    (Placeable ?o ?s)           ; ?s is the goal surface for ?o
    (Found ?o)                  ; detected (or localised before this plan)
    (HandEmpty)
    (BConf ?q) (AtBConf ?q)
    (PoseB ?o ?pb ?s)           ; ?pb is a belief pose of ?o on ?s (sample-PoseB)
    (Pose ?o ?p ?s)             ; ?p is a pose of ?o on ?s
    (Vis ?o ?pb ?bq ?hq ?ht)    ; ?pb is seen from ?bq with head ?hq (inverse-visibility)
    (Grasp ?o ?g)
    (Kin ?o ?p ?s ?g ?q)        ; grasping ?o at ?p with ?g from base ?q (inverse-kinematics)
    (BMotion ?q1 ?t ?q2)        ; ?t moves the base from ?q1 to ?q2 (plan-base-motion)
    (Supported ?o ?p ?s) (AtPoseB ?o ?p)
    (Holding ?o ?g)
    (At ?o ?s))
  (:functions
    (DetectCost ?o ?s ?r ?pb ?bq) ; c_a / (bel(x_r, x_s) x view share), clipped
    (MoveCost ?t))              ; 1 + length of ?t [m]

  (:action move_base
    :parameters (?q1 ?q2 ?t)
    :precondition (and (AtBConf ?q1) (BMotion ?q1 ?t ?q2))
    :effect (and (AtBConf ?q2) (not (AtBConf ?q1))
                 (increase (total-cost) (MoveCost ?t))))

  (:action detect
    :parameters (?o ?s ?r ?pb ?bq ?hq ?ht)
    :precondition (and (IsItem ?o) (IsSurf ?s) (IsRoom ?r) (InRoom ?s ?r)
                       (AtBConf ?bq) (PoseB ?o ?pb ?s)
                       (Vis ?o ?pb ?bq ?hq ?ht) (not (Found ?o)))
    :effect (and (Supported ?o ?pb ?s) (AtPoseB ?o ?pb) (Found ?o)
                 (At ?o ?s)  ; seen on the goal surface = task done
                 (increase (total-cost) (DetectCost ?o ?s ?r ?pb ?bq))))

  (:action pick
    :parameters (?o ?p ?s ?g ?q)
    :precondition (and (IsItem ?o) (AtPoseB ?o ?p) (Supported ?o ?p ?s)
                       (Kin ?o ?p ?s ?g ?q) (AtBConf ?q) (HandEmpty))
    :effect (and (Holding ?o ?g) (not (HandEmpty)) (not (AtPoseB ?o ?p))
                 (not (Supported ?o ?p ?s)) (not (At ?o ?s))
                 (increase (total-cost) 0)))

  (:action place
    :parameters (?o ?p ?s ?g ?q)
    :precondition (and (Holding ?o ?g) (Placeable ?o ?s) (Pose ?o ?p ?s)
                       (Kin ?o ?p ?s ?g ?q) (AtBConf ?q))
    :effect (and (HandEmpty) (not (Holding ?o ?g)) (AtPoseB ?o ?p) (Supported ?o ?p ?s)
                 (At ?o ?s)
                 (increase (total-cost) 0))))
